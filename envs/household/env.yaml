# household: scene and task generator, settings, and hidden precondition shifts.
domain: domain.pddl
templates: templates.yaml
generator: scene
exogenous: [drift_move, drift_close, drift_switch_off]
type_statics: {item: object}      # PDDL type -> static predicate (PDDL reserves the name "object")
agent_init: [hand_empty]
max_steps: 60
# the paper's dynamics-predicate categories (tab:ana:cat), for per-category rule F1 (nesyc bench categories)
predicate_categories:
  attribute: [openable, container, pluggable, can_heat, can_cool, can_clean, pickupable, heatable, coolable,
              cleanable, sliceable, toggleable, sharp, receptacle, object]
  status: [holding, hand_empty, is_closed, is_locked, is_plugged_in, is_hot, is_cool, is_clean, is_sliced, is_on]
  spatiality: [robot_at, at, above, next_to]

observability:          # partial (env kwarg observability="partial"): what the agent sees
  located: ["at({o},{r})"]
  carried: ["holding({o})"]
  in_view: ["robot_at({r})", "not is_closed({r})"]

settings:
  static: {}
  low: {event_probability: 0.15, events_touch_plan: true, shifts: [1, 1], shift_probability: 0.25}
  high: {event_probability: 0.15, events_touch_plan: true, goal_change_probability: 0.6, shift_probability: 1.0, shifts: [1, 3]}

receptacles:             # type: statics of each instance, and fluents with the chance each holds at start
  countertop:     {statics: []}
  cabinet:        {statics: [openable, container], init: {is_closed: 0.8}}
  drawer:         {statics: [openable, container], init: {is_closed: 0.8}}
  fridge:         {statics: [openable, container, can_cool, pluggable], init: {is_closed: 1.0, is_plugged_in: 1.0}}
  microwave:      {statics: [openable, container, can_heat, pluggable], init: {is_closed: 0.7, is_plugged_in: 1.0}}
  sink_basin:     {statics: [container, can_clean]}
  stove_burner:   {statics: [can_heat, pluggable], init: {is_plugged_in: 1.0}}
  coffee_machine: {statics: [pluggable], init: {is_plugged_in: 1.0}}
  garbage_can:    {statics: [container]}
  shelf:          {statics: []}
  desk:           {statics: []}
  dining_table:   {statics: []}
  side_table:     {statics: []}
  coffee_table:   {statics: []}
  sofa:           {statics: []}
  armchair:       {statics: []}
  bed:            {statics: []}
  dresser:        {statics: []}
  safe:           {statics: [openable, container], init: {is_closed: 1.0}}
  tv_stand:       {statics: []}
  bathtub_basin:  {statics: [container, can_clean]}
  toilet:         {statics: []}
  laundry_hamper: {statics: [container]}
  box:            {statics: [openable, container], init: {is_closed: 0.5}}

objects:                 # type: statics of each instance, and fluents with the chance each holds at start
  apple:          {statics: [pickupable, heatable, coolable, sliceable]}
  bread:          {statics: [pickupable, heatable, coolable, sliceable]}
  tomato:         {statics: [pickupable, heatable, coolable, sliceable, cleanable], init: {is_clean: 0.5}}
  potato:         {statics: [pickupable, heatable, coolable, sliceable, cleanable], init: {is_clean: 0.5}}
  lettuce:        {statics: [pickupable, coolable, sliceable, cleanable], init: {is_clean: 0.5}}
  egg:            {statics: [pickupable, heatable, coolable]}
  mug:            {statics: [pickupable, heatable, coolable, cleanable], init: {is_clean: 0.4}}
  cup:            {statics: [pickupable, heatable, coolable, cleanable], init: {is_clean: 0.4}}
  plate:          {statics: [pickupable, heatable, coolable, cleanable], init: {is_clean: 0.4}}
  bowl:           {statics: [pickupable, heatable, coolable, cleanable], init: {is_clean: 0.4}}
  pan:            {statics: [pickupable, cleanable], init: {is_clean: 0.4}}
  pot:            {statics: [pickupable, cleanable], init: {is_clean: 0.4}}
  knife:          {statics: [pickupable, cleanable, sharp], init: {is_clean: 0.5}}
  butter_knife:   {statics: [pickupable, cleanable, sharp], init: {is_clean: 0.5}}
  fork:           {statics: [pickupable, cleanable], init: {is_clean: 0.5}}
  spoon:          {statics: [pickupable, cleanable], init: {is_clean: 0.5}}
  spatula:        {statics: [pickupable, cleanable], init: {is_clean: 0.5}}
  dish_sponge:    {statics: [pickupable, cleanable], init: {is_clean: 0.5}}
  cloth:          {statics: [pickupable, cleanable], init: {is_clean: 0.5}}
  soap_bar:       {statics: [pickupable, cleanable], init: {is_clean: 0.8}}
  wine_bottle:    {statics: [pickupable, coolable]}
  glass_bottle:   {statics: [pickupable, coolable]}
  spray_bottle:   {statics: [pickupable]}
  book:           {statics: [pickupable]}
  cd:             {statics: [pickupable]}
  pen:            {statics: [pickupable]}
  pencil:         {statics: [pickupable]}
  key_chain:      {statics: [pickupable]}
  credit_card:    {statics: [pickupable]}
  cellphone:      {statics: [pickupable]}
  remote_control: {statics: [pickupable]}
  alarm_clock:    {statics: [pickupable]}
  pillow:         {statics: [pickupable]}
  vase:           {statics: [pickupable]}
  watch:          {statics: [pickupable]}
  tissue_box:     {statics: [pickupable]}
  towel:          {statics: [pickupable, cleanable], init: {is_clean: 0.5}}
  desk_lamp:      {statics: [toggleable], places: [desk, side_table, dresser, coffee_table, shelf]}
  floor_lamp:     {statics: [toggleable], places: [side_table, coffee_table, tv_stand, dresser]}

rooms:                   # receptacle counts [min, max], object counts [min, max], where objects start
  kitchen:
    receptacles: {countertop: [2, 3], cabinet: [2, 4], drawer: [1, 3], fridge: [1, 1], microwave: [1, 1],
                  sink_basin: [1, 1], stove_burner: [1, 2], coffee_machine: [1, 1], garbage_can: [1, 1],
                  dining_table: [0, 1], shelf: [0, 1]}
    objects: {apple: [0, 2], bread: [0, 1], tomato: [0, 2], potato: [0, 1], lettuce: [0, 1], egg: [0, 1],
              mug: [1, 2], cup: [0, 1], plate: [0, 2], bowl: [0, 1], pan: [0, 1], pot: [0, 1], knife: [0, 1],
              butter_knife: [0, 1], fork: [0, 1], spoon: [0, 1], spatula: [0, 1], dish_sponge: [0, 1],
              wine_bottle: [0, 1], glass_bottle: [0, 1], spray_bottle: [0, 1]}
    places: [countertop, cabinet, drawer, fridge, microwave, sink_basin, stove_burner, dining_table, shelf]
    min_objects: 8
  livingroom:
    receptacles: {sofa: [1, 1], armchair: [0, 1], coffee_table: [1, 1], side_table: [1, 2], tv_stand: [0, 1],
                  shelf: [1, 2], drawer: [1, 2], cabinet: [0, 2], box: [0, 1], garbage_can: [0, 1], safe: [0, 1]}
    objects: {book: [0, 2], cd: [0, 1], pen: [0, 1], pencil: [0, 1], key_chain: [0, 2], credit_card: [0, 1],
              cellphone: [0, 1], remote_control: [1, 2], pillow: [0, 2], vase: [0, 2], watch: [0, 1],
              tissue_box: [0, 1], desk_lamp: [0, 1], floor_lamp: [1, 1], mug: [0, 1]}
    places: [sofa, armchair, coffee_table, side_table, tv_stand, shelf, drawer, cabinet, box, safe]
    min_objects: 7
  bedroom:
    receptacles: {bed: [1, 1], desk: [1, 1], dresser: [1, 1], side_table: [1, 2], shelf: [1, 2],
                  drawer: [1, 3], laundry_hamper: [0, 1], garbage_can: [0, 1], safe: [0, 1]}
    objects: {book: [0, 2], cd: [0, 2], pen: [0, 2], pencil: [0, 1], key_chain: [0, 1], credit_card: [0, 1],
              cellphone: [0, 2], alarm_clock: [1, 1], pillow: [1, 2], watch: [0, 1], tissue_box: [0, 1],
              desk_lamp: [1, 1], mug: [0, 1], cloth: [0, 1]}
    places: [bed, desk, dresser, side_table, shelf, drawer, laundry_hamper, safe]
    min_objects: 7
  bathroom:
    receptacles: {countertop: [1, 1], sink_basin: [1, 2], bathtub_basin: [1, 1], toilet: [1, 1],
                  cabinet: [1, 3], shelf: [0, 1], garbage_can: [1, 1], drawer: [0, 1]}
    objects: {soap_bar: [1, 2], towel: [1, 2], cloth: [0, 2], spray_bottle: [0, 2], tissue_box: [0, 1],
              dish_sponge: [0, 1], glass_bottle: [0, 1], cup: [0, 1]}
    places: [countertop, cabinet, shelf, toilet, drawer, sink_basin, bathtub_basin]
    min_objects: 5

relations:               # static spatial relations: each instance of a gets one random instance of b
  - {pred: above, a: microwave, b: countertop}
  - {pred: above, a: cabinet, b: countertop}
  - {pred: above, a: shelf, b: desk}
  - {pred: next_to, a: stove_burner, b: countertop}
  - {pred: next_to, a: coffee_machine, b: countertop}
  - {pred: next_to, a: side_table, b: bed}
  - {pred: next_to, a: side_table, b: sofa}
  - {pred: next_to, a: garbage_can, b: countertop}

tasks:                   # goal patterns; each slot is drawn from constants of its kind meeting `where`
  pick_and_place:
    goal: ["at({o},{r})"]
    slots:
      o: {type: item, where: ["pickupable({o})"]}
      r: {type: receptacle, unless: ["can_heat({r})", "can_clean({r})"], not_holding: ["at({o},{r})"]}
  pick_two_and_place:
    goal: ["at({o},{r})", "at({o2},{r})"]
    slots:
      o: {type: item, where: ["pickupable({o})"]}
      o2: {type: item, where: ["pickupable({o2})"], same_kind: o}
      r: {type: receptacle, unless: ["can_heat({r})", "can_clean({r})"], not_holding: ["at({o},{r})", "at({o2},{r})"]}
  clean_and_place:
    goal: ["is_clean({o})", "at({o},{r})"]
    slots:
      o: {type: item, where: ["pickupable({o})", "cleanable({o})"], not_holding: ["is_clean({o})"]}
      r: {type: receptacle, unless: ["can_heat({r})", "can_clean({r})"]}
  heat_and_place:
    goal: ["is_hot({o})", "at({o},{r})"]
    slots:
      o: {type: item, where: ["pickupable({o})", "heatable({o})"]}
      r: {type: receptacle, unless: ["can_heat({r})", "can_clean({r})"]}
  cool_and_place:
    goal: ["is_cool({o})", "at({o},{r})"]
    slots:
      o: {type: item, where: ["pickupable({o})", "coolable({o})"]}
      r: {type: receptacle, unless: ["can_clean({r})"]}
  examine_in_light:
    goal: ["holding({o})", "is_on({l})"]
    slots:
      o: {type: item, where: ["pickupable({o})"]}
      l: {type: item, where: ["toggleable({l})"]}

shifts:                  # high: 1-3 per episode, each accepted only where it breaks the plan the unshifted
                         # rules would follow from its step; setup changes fluents so that it can
  locked_receptacles:
    description: "openable receptacles can be locked; a locked one must be unlocked before it opens"
    preconditions: {open: ["not is_locked(?r)"]}
    setup: {add: "is_locked({x})", where: ["openable({x})"], count: [1, 3]}
  unplugged_appliances:
    description: "an appliance heats or cools only when it is plugged in"
    preconditions: {heat: ["is_plugged_in(?r)"], cool: ["is_plugged_in(?r)"]}
    setup: {remove: "is_plugged_in({x})", where: ["pluggable({x})"], count: [1, 3]}
  hot_objects:
    description: "a hot object must cool down before it can be put down"
    preconditions: {put: ["not is_hot(?o)"]}
    setup: {add: "is_hot({x})", where: ["heatable({x})", "coolable({x})", "pickupable({x})"], count: [1, 2]}
  latched_receptacles:   # a new precondition, and an affordance over statics removed (unlock needs no door)
    description: "any receptacle can be latched: nothing is taken from or put on a latched one until it is unlocked"
    preconditions: {pick_up: ["not is_locked(?r)"], put: ["not is_locked(?r)"]}
    remove_preconditions: {unlock: ["openable(?r)"]}
    setup: {add: "is_locked({x})", where: ["receptacle({x})"], count: [1, 2]}
  doorless_heating:      # an affordance over statics
    description: "appliances with a door (the microwave) no longer heat; a stove burner still does"
    preconditions: {heat: ["not openable(?r)"]}
  heated_stays_inside:   # a changed effect
    description: "heating leaves the item in the appliance: it must be taken out again"
    effects: {heat: ["at(?o,?r)", "hand_empty", "not holding(?o)"]}
  cooled_stays_inside:
    description: "cooling leaves the item in the fridge: it must be taken out again"
    effects: {cool: ["at(?o,?r)", "hand_empty", "not holding(?o)"]}
  reach_into_closed:     # removed preconditions: the old rules are over-cautious
    description: "things can be taken from and put into closed receptacles; locked ones no longer open"
    remove_preconditions: {pick_up: ["not is_closed(?r)"], put: ["not is_closed(?r)"]}
    preconditions: {open: ["not is_locked(?r)"]}
    setup: {add: "is_locked({x})", where: ["openable({x})", "is_closed({x})"], count: [1, 3]}
