# virtualhome: scene and task generator, settings, and hidden precondition shifts.
domain: domain.pddl
templates: templates.yaml
generator: scene
receptacle_type: thing
object_type: thing
room_type: room
room_relation: "in_room({x},{room})"
exogenous: [ev_switch_off, ev_close, ev_move]
type_statics: {thing: object}
agent_init: [hand_empty]
max_steps: 50
# the paper's dynamics-predicate categories (tab:ana:cat), for per-category rule F1 (nesyc bench categories)
predicate_categories:
  attribute: [grabbable, can_open, has_switch, sittable, surface, container, drinkable, has_plug, lookable,
              washer, object, room]
  status: [holding, hand_empty, closed, switched_on, plugged_in, sitting, dirty, locked]
  spatiality: [in_room, close_to, "on", inside, sitting_on]  # "on" quoted: YAML reads a bare on as true
placement:
  requires_any: ["surface({r})", "container({r})"]
  rules: [{if: "container({r})", atom: "inside({o},{r})"}]
  default: "on({o},{r})"

observability:          # partial (env kwarg observability="partial"): what the agent sees
  located: ["on({o},{r})", "inside({o},{r})"]
  carried: ["holding({o})"]
  in_view: ["close_to({r})", "not closed({r})"]

settings:
  static: {}
  low: {event_probability: 0.15, events_touch_plan: true, shifts: [1, 1], shift_probability: 0.25}
  high: {event_probability: 0.15, events_touch_plan: true, goal_change_probability: 0.6, shift_probability: 1.0, shifts: [1, 3]}

receptacles:             # furniture and appliances (never grabbable)
  kitchen_table:   {statics: [surface]}
  kitchen_counter: {statics: [surface]}
  coffee_table:    {statics: [surface]}
  desk:            {statics: [surface]}
  bookshelf:       {statics: [surface]}
  bed:             {statics: [sittable, surface]}
  sofa:            {statics: [sittable, surface]}
  chair:           {statics: [sittable]}
  toilet:          {statics: [sittable]}
  fridge:          {statics: [can_open, container, has_plug], init: {closed: 1.0, plugged_in: 1.0}}
  microwave:       {statics: [can_open, container, has_switch, has_plug], init: {closed: 0.8, plugged_in: 1.0}}
  dishwasher:      {statics: [can_open, container, has_switch, has_plug], init: {closed: 1.0, plugged_in: 1.0}}
  washing_machine: {statics: [can_open, container, has_switch, has_plug], init: {closed: 1.0, plugged_in: 1.0}}
  kitchen_cabinet: {statics: [can_open, container], init: {closed: 0.8}}
  cabinet:         {statics: [can_open, container], init: {closed: 0.8}}
  closet:          {statics: [can_open, container], init: {closed: 1.0}}
  sink:            {statics: [washer, container]}
  stove:           {statics: [has_switch, has_plug, surface], init: {plugged_in: 1.0}}
  coffee_maker:    {statics: [has_switch, has_plug], init: {plugged_in: 1.0}}
  tv:              {statics: [has_switch, has_plug, lookable], init: {plugged_in: 1.0, switched_on: 0.2}}
  computer:        {statics: [has_switch, has_plug, lookable], init: {plugged_in: 1.0}}
  radio:           {statics: [has_switch, has_plug], init: {plugged_in: 1.0}}
  table_lamp:      {statics: [has_switch, has_plug], init: {plugged_in: 1.0, switched_on: 0.3}}
  light:           {statics: [has_switch], init: {switched_on: 0.5}}
  painting:        {statics: [lookable]}
  window:          {statics: [can_open, lookable], init: {closed: 0.7}}

objects:                 # grabbable things
  apple:          {statics: [grabbable]}
  banana:         {statics: [grabbable]}
  bread_slice:    {statics: [grabbable]}
  cereal:         {statics: [grabbable]}
  milk:           {statics: [grabbable, drinkable]}
  juice:          {statics: [grabbable, drinkable]}
  water_glass:    {statics: [grabbable, drinkable], init: {dirty: 0.3}}
  wine_glass:     {statics: [grabbable, drinkable], init: {dirty: 0.3}}
  mug:            {statics: [grabbable, drinkable], init: {dirty: 0.3}}
  plate:          {statics: [grabbable], init: {dirty: 0.4}}
  book:           {statics: [grabbable, lookable]}
  magazine:       {statics: [grabbable, lookable]}
  newspaper:      {statics: [grabbable, lookable]}
  remote_control: {statics: [grabbable]}
  cellphone:      {statics: [grabbable, lookable]}
  pillow:         {statics: [grabbable]}
  towel:          {statics: [grabbable], init: {dirty: 0.3}}
  toothbrush:     {statics: [grabbable]}
  keyboard:       {statics: [grabbable]}
  clothes_shirt:  {statics: [grabbable], init: {dirty: 0.5}}

rooms:
  kitchen:
    receptacles: {kitchen_table: [1, 1], kitchen_counter: [1, 2], chair: [1, 2], fridge: [1, 1],
                  microwave: [1, 1], dishwasher: [0, 1], kitchen_cabinet: [1, 2], sink: [1, 1], stove: [1, 1],
                  coffee_maker: [0, 1], light: [1, 1], window: [0, 1]}
    objects: {apple: [0, 2], banana: [0, 1], bread_slice: [0, 1], cereal: [0, 1], milk: [0, 1], juice: [0, 1],
              water_glass: [0, 2], wine_glass: [0, 1], mug: [0, 2], plate: [1, 2]}
    min_objects: 6
  living_room:
    receptacles: {sofa: [1, 1], chair: [0, 2], coffee_table: [1, 1], bookshelf: [1, 1], cabinet: [0, 1],
                  tv: [1, 1], radio: [0, 1], table_lamp: [0, 1], light: [1, 1], painting: [0, 1], window: [0, 1]}
    objects: {book: [0, 2], magazine: [0, 1], newspaper: [0, 1], remote_control: [1, 1], cellphone: [0, 1],
              pillow: [0, 2], mug: [0, 1], wine_glass: [0, 1], apple: [0, 1]}
    min_objects: 5
  bedroom:
    receptacles: {bed: [1, 1], desk: [1, 1], chair: [1, 1], closet: [1, 1], bookshelf: [0, 1], computer: [0, 1],
                  table_lamp: [1, 1], light: [1, 1], washing_machine: [0, 1], window: [0, 1]}
    objects: {book: [0, 2], cellphone: [0, 1], pillow: [1, 2], keyboard: [0, 1], clothes_shirt: [0, 2],
              towel: [0, 1], magazine: [0, 1], water_glass: [0, 1], toothbrush: [0, 1]}
    min_objects: 5

tasks:
  pick_and_place_on:
    goal: ["on({o},{s})"]
    slots:
      o: {type: thing, where: ["grabbable({o})"]}
      s: {type: thing, where: ["surface({s})"], not_holding: ["on({o},{s})"]}
  pick_and_place_in:
    goal: ["inside({o},{c})"]
    slots:
      o: {type: thing, where: ["grabbable({o})"]}
      c: {type: thing, where: ["container({c})"], unless: ["washer({c})", "has_switch({c})"], not_holding: ["inside({o},{c})"]}
  pick_and_sit:
    goal: ["holding({o})", "sitting_on({s})"]
    slots:
      o: {type: thing, where: ["grabbable({o})"]}
      s: {type: thing, where: ["sittable({s})"]}
  switch_on:
    goal: ["switched_on({x})"]
    slots:
      x: {type: thing, where: ["has_switch({x})"], not_holding: ["switched_on({x})"]}

shifts:                  # high: 1-3 per episode, each accepted only where it breaks the plan the unshifted
                         # rules would follow from its step; setup changes fluents so that it can
  locked_doors:
    description: "things that open can be locked; a locked one must be unlocked before it opens"
    preconditions: {open: ["not locked(?x)"]}
    setup: {add: "locked({x})", where: ["can_open({x})"], count: [1, 2]}
  unplugged_devices:
    description: "a device switches on only when it is plugged in"
    preconditions: {switch_on: ["plugged_in(?x)"]}
    setup: {remove: "plugged_in({x})", where: ["has_switch({x})", "has_plug({x})"], count: [1, 2]}
  running_appliances:
    description: "nothing can be put onto or into an appliance while it is switched on"
    preconditions: {put_back: ["not switched_on(?s)"], put_in: ["not switched_on(?c)"]}
    setup: {add: "switched_on({x})", where: ["has_switch({x})", "surface({x})"], count: [1, 1]}
  latched_surfaces:      # a new precondition, and an affordance over statics removed (unlock needs no door)
    description: "a surface can be latched: nothing is put on a latched one until it is unlocked"
    preconditions: {put_back: ["not locked(?s)"]}
    remove_preconditions: {unlock: ["can_open(?x)"]}
    setup: {add: "locked({x})", where: ["surface({x})"], count: [1, 2]}
  soft_seats:            # an affordance over statics
    description: "beds and sofas (seats that are surfaces) can no longer be sat on; chairs still can"
    preconditions: {sit: ["not surface(?s)"]}
  hands_free_to_switch:
    description: "a device switches on only with free hands"
    preconditions: {switch_on: ["hand_empty"]}
  hatch_doors:           # removed preconditions: the old rules are over-cautious
    description: "things can be put into closed containers; locked ones no longer open"
    remove_preconditions: {put_in: ["not closed(?c)"]}
    preconditions: {open: ["not locked(?x)"]}
    setup: {add: "locked({x})", where: ["can_open({x})", "closed({x})"], count: [1, 2]}
