# virtualhome: observation, command and instruction templates (nesyc_cli/parsers/template.py),
# and the `render` section the environment writes its observations with (nesyc_cli/envs/render.py).
observations:
  - pattern: "You are in the {room}, where you see {xs}."
    lists: [xs]
    static: ["room({room})", "in_room({xs},{room})", "object({xs})"]
  # outcomes of commands
  - {pattern: "You walk to the {x}.", remove: ["close_to(_)"], add: ["close_to({x})"]}
  - {pattern: "You grab the {x}.", remove: ["hand_empty", "on({x},_)", "inside({x},_)"], add: ["holding({x})"]}
  - {pattern: "You open the {x}.", remove: ["closed({x})"]}
  - {pattern: "You close the {x}.", add: ["closed({x})"]}
  - {pattern: "You put the {x} back on the {s}.", remove: ["holding({x})"], add: ["on({x},{s})", "hand_empty"]}
  - {pattern: "You put the {x} in the {c}.", remove: ["holding({x})"], add: ["inside({x},{c})", "hand_empty"]}
  - {pattern: "You switch on the {x}.", add: ["switched_on({x})"]}
  - {pattern: "You switch off the {x}.", remove: ["switched_on({x})"]}
  - {pattern: "You sit on the {s}.", add: ["sitting", "sitting_on({s})"]}
  - {pattern: "You stand up.", remove: ["sitting", "sitting_on(_)"]}
  - {pattern: "You look at the {x}."}
  - {pattern: "You drink from the {x}.", add: ["dirty({x})"]}
  - {pattern: "You wash the {x} in the {s}.", remove: ["dirty({x})"]}
  - {pattern: "You plug in the {x}.", add: ["plugged_in({x})"]}
  - {pattern: "You unlock the {x}.", remove: ["locked({x})"]}
  # outcomes of exogenous events
  - {pattern: "The {x} turns off.", remove: ["switched_on({x})"]}
  - {pattern: "The {x} closes by itself.", add: ["closed({x})"]}
  - {pattern: "Someone moved the {y} from the {from} to the {to}.", remove: ["on({y},{from})"], add: ["on({y},{to})"]}
  # states and relations
  - {pattern: "You are holding the {x}.", remove: ["hand_empty"], add: ["holding({x})"]}
  - {pattern: "Your hands are empty.", remove: ["holding(_)"], add: ["hand_empty"]}
  - {pattern: "You are sitting on the {s}.", add: ["sitting", "sitting_on({s})"]}
  - {pattern: "You are standing.", remove: ["sitting", "sitting_on(_)"]}
  - {pattern: "You are close to {ys}.", lists: [ys], add: ["close_to({ys})"]}
  - {pattern: "You are no longer close to the {y}.", remove: ["close_to({y})"]}
  - {pattern: "The {x} is CLOSED.", add: ["closed({x})"]}
  - {pattern: "The {x} is OPEN.", remove: ["closed({x})"]}
  - {pattern: "The {x} is ON.", add: ["switched_on({x})"]}
  - {pattern: "The {x} is OFF.", remove: ["switched_on({x})"]}
  - {pattern: "The {x} is PLUGGED_IN.", add: ["plugged_in({x})"]}
  - {pattern: "The {x} is PLUGGED_OUT.", remove: ["plugged_in({x})"]}
  - {pattern: "The {x} is LOCKED.", add: ["locked({x})"]}
  - {pattern: "The {x} is UNLOCKED.", remove: ["locked({x})"]}
  - {pattern: "The {x} is DIRTY.", add: ["dirty({x})"]}
  - {pattern: "The {x} is CLEAN.", remove: ["dirty({x})"]}
  - {pattern: "There is nothing on the {s}.", remove: ["on(_,{s})"]}
  - {pattern: "On the {s}, there is {xs}.", lists: [xs], remove: ["on(_,{s})"], add: ["on({xs},{s})"]}
  - {pattern: "There is nothing inside the {c}.", remove: ["inside(_,{c})"]}
  - {pattern: "Inside the {c}, there is {xs}.", lists: [xs], remove: ["inside(_,{c})"], add: ["inside({xs},{c})"]}
  # properties
  - {pattern: "GRABBABLE: {xs}.", lists: [xs], static: ["grabbable({xs})"]}
  - {pattern: "CAN_OPEN: {xs}.", lists: [xs], static: ["can_open({xs})"]}
  - {pattern: "HAS_SWITCH: {xs}.", lists: [xs], static: ["has_switch({xs})"]}
  - {pattern: "HAS_PLUG: {xs}.", lists: [xs], static: ["has_plug({xs})"]}
  - {pattern: "SITTABLE: {xs}.", lists: [xs], static: ["sittable({xs})"]}
  - {pattern: "SURFACES: {xs}.", lists: [xs], static: ["surface({xs})"]}
  - {pattern: "CONTAINERS: {xs}.", lists: [xs], static: ["container({xs})"]}
  - {pattern: "DRINKABLE: {xs}.", lists: [xs], static: ["drinkable({xs})"]}
  - {pattern: "LOOKABLE: {xs}.", lists: [xs], static: ["lookable({xs})"]}
  - {pattern: "CAN_WASH_IN: {xs}.", lists: [xs], static: ["washer({xs})"]}

ignore:
  - "Your (?:new )?task is to: .*"

actions:
  - {pattern: "walk to {x}", atom: "walk({x})"}
  - {pattern: "grab {x}", atom: "grab({x})"}
  - {pattern: "open {x}", atom: "open({x})"}
  - {pattern: "close {x}", atom: "close({x})"}
  - {pattern: "put {x} on {s}", atom: "put_back({x},{s})"}
  - {pattern: "put {x} in {c}", atom: "put_in({x},{c})"}
  - {pattern: "switch on {x}", atom: "switch_on({x})"}
  - {pattern: "switch off {x}", atom: "switch_off({x})"}
  - {pattern: "sit on {s}", atom: "sit({s})"}
  - {pattern: "stand up", atom: "stand_up"}
  - {pattern: "look at {x}", atom: "look_at({x})"}
  - {pattern: "drink {x}", atom: "drink({x})"}
  - {pattern: "wash {x} in {s}", atom: "wash({x},{s})"}
  - {pattern: "plug in {x}", atom: "plug_in({x})"}
  - {pattern: "unlock {x}", atom: "unlock({x})"}

instructions:
  - {pattern: "Grab the {o} and sit on the {s}.", goal: ["holding({o})", "sitting_on({s})"]}
  - {pattern: "Fetch the {o}, then take a seat on the {s}.", goal: ["holding({o})", "sitting_on({s})"]}
  - {pattern: "Scour the room for the {o}, grab it, and ease yourself onto the {s}.", goal: ["holding({o})", "sitting_on({s})"]}
  - {pattern: "Get the {o} and relax on the {s}.", goal: ["holding({o})", "sitting_on({s})"]}
  - {pattern: "Put the {o} in the {c}.", goal: ["inside({o},{c})"]}
  - {pattern: "Find the {o} and store it inside the {c}.", goal: ["inside({o},{c})"]}
  - {pattern: "Could you place the {o} into the {c}?", goal: ["inside({o},{c})"]}
  - {pattern: "Put the {o} on the {s}.", goal: ["on({o},{s})"]}
  - {pattern: "Locate the {o} and place it on the {s}.", goal: ["on({o},{s})"]}
  - {pattern: "Detect the {o} and convey it onto the {s}.", goal: ["on({o},{s})"]}
  - {pattern: "Can you place the {o} upon the {s}?", goal: ["on({o},{s})"]}
  - {pattern: "Scout for the {o}, hold it, and position it on the {s}.", goal: ["on({o},{s})"]}
  - {pattern: "Turn on the {x}.", goal: ["switched_on({x})"]}
  - {pattern: "Switch on the {x}.", goal: ["switched_on({x})"]}
  - {pattern: "Please power on the {x}.", goal: ["switched_on({x})"]}
  - {pattern: "Could you turn the {x} on?", goal: ["switched_on({x})"]}

render:
  articles: false
  task: "Your task is to: {instruction}"
  new_task: "Your new task is to: {instruction}"
  describe:
    - "You are in the {room}, where you see {xs}."
    - "You are holding the {x}."
    - "Your hands are empty."
    - "You are sitting on the {s}."
    - "You are standing."
    - "You are close to {ys}."
    - "You are no longer close to the {y}."
    - "The {x} is CLOSED."
    - "The {x} is OPEN."
    - "The {x} is ON."
    - "The {x} is OFF."
    - "The {x} is PLUGGED_IN."
    - "The {x} is PLUGGED_OUT."
    - "The {x} is LOCKED."
    - "The {x} is UNLOCKED."
    - "The {x} is DIRTY."
    - "The {x} is CLEAN."
    - "On the {s}, there is {xs}."
    - "Inside the {c}, there is {xs}."
    - "There is nothing on the {s}."
    - "There is nothing inside the {c}."
    - "GRABBABLE: {xs}."
    - "CAN_OPEN: {xs}."
    - "HAS_SWITCH: {xs}."
    - "HAS_PLUG: {xs}."
    - "SITTABLE: {xs}."
    - "SURFACES: {xs}."
    - "CONTAINERS: {xs}."
    - "DRINKABLE: {xs}."
    - "LOOKABLE: {xs}."
    - "CAN_WASH_IN: {xs}."
  conditions:
    "The {x} is OPEN.": ["can_open({x})"]
    "The {x} is OFF.": ["has_switch({x})"]
    "There is nothing on the {s}.": ["surface({s})"]
    "On the {s}, there is {xs}.": ["surface({s})"]
    "There is nothing inside the {c}.": ["container({c})"]
    "Inside the {c}, there is {xs}.": ["container({c})"]
  outcomes:
    walk:
      say: "You walk to the {x}."
      also: [["You are close to {ys}."], ["The {x} is CLOSED.", "The {x} is OPEN."], ["The {x} is ON.", "The {x} is OFF."],
             [{pattern: "On the {s}, there is {xs}.", bind: {s: x}}, {pattern: "There is nothing on the {s}.", bind: {s: x}}],
             [{pattern: "Inside the {c}, there is {xs}.", bind: {c: x}}, {pattern: "There is nothing inside the {c}.", bind: {c: x}}]]
    grab: "You grab the {x}."
    open:
      say: "You open the {x}."
      also: [["You are close to {ys}."],
             [{pattern: "Inside the {c}, there is {xs}.", bind: {c: x}}, {pattern: "There is nothing inside the {c}.", bind: {c: x}}]]
    close: "You close the {x}."
    put_back: "You put the {x} back on the {s}."
    put_in: "You put the {x} in the {c}."
    switch_on: "You switch on the {x}."
    switch_off: "You switch off the {x}."
    sit: "You sit on the {s}."
    stand_up: "You stand up."
    look_at: "You look at the {x}."
    drink: "You drink from the {x}."
    wash: "You wash the {x} in the {s}."
    plug_in: "You plug in the {x}."
    unlock: "You unlock the {x}."
    ev_switch_off: "The {x} turns off."
    ev_close: "The {x} closes by itself."
    ev_move: "Someone moved the {y} from the {from} to the {to}."
