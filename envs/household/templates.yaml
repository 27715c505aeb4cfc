# household: observation, command and instruction templates (read by nesyc_cli/parsers/template.py),
# and the `render` section the environment writes its observations with (nesyc_cli/envs/render.py).
observations:
  - pattern: "Looking quickly around you, you see {rs}."
    lists: [rs]
    static: ["receptacle({rs})"]
  # outcomes of commands
  - {pattern: "You arrive at the {r}.", remove: ["robot_at(_)"], add: ["robot_at({r})"]}
  - {pattern: "You open the {r}.", remove: ["is_closed({r})"]}
  - {pattern: "You close the {r}.", add: ["is_closed({r})"]}
  - {pattern: "You unlock the {r}.", remove: ["is_locked({r})"]}
  - {pattern: "You plug in the {r}.", add: ["is_plugged_in({r})"]}
  - {pattern: "You pick up the {o} from the {r}.", remove: ["at({o},{r})", "hand_empty"], add: ["holding({o})"]}
  - {pattern: "You put the {o} in/on the {r}.", remove: ["holding({o})"], add: ["at({o},{r})", "hand_empty"]}
  - {pattern: "You heat the {o} using the {r}.", remove: ["is_cool({o})"], add: ["is_hot({o})"]}
  - {pattern: "You cool the {o} using the {r}.", remove: ["is_hot({o})"], add: ["is_cool({o})"]}
  - {pattern: "You clean the {o} using the {r}.", add: ["is_clean({o})"]}
  - {pattern: "You slice the {o} with the {k}.", add: ["is_sliced({o})"]}
  - {pattern: "You turn on the {l}.", add: ["is_on({l})"]}
  - {pattern: "You turn off the {l}.", remove: ["is_on({l})"]}
  - {pattern: "You examine the {o}."}
  - {pattern: "You inspect the {r}."}
  # outcomes of exogenous events
  - {pattern: "Someone moved the {o} from the {from} to the {to}.", remove: ["at({o},{from})"], add: ["at({o},{to})"]}
  - {pattern: "The {r} swings shut.", add: ["is_closed({r})"]}
  - {pattern: "The {l} switches off by itself.", remove: ["is_on({l})"]}
  # states and contents
  - {pattern: "You are holding the {o}.", remove: ["hand_empty", "at({o},_)"], add: ["holding({o})"]}
  - {pattern: "Your hands are empty.", remove: ["holding(_)"], add: ["hand_empty"]}
  - {pattern: "The {r} is closed.", add: ["is_closed({r})"]}
  - {pattern: "The {r} is open.", remove: ["is_closed({r})"]}
  - {pattern: "The {r} is locked.", add: ["is_locked({r})"]}
  - {pattern: "The {r} is unlocked.", remove: ["is_locked({r})"]}
  - {pattern: "The {r} is plugged in.", add: ["is_plugged_in({r})"]}
  - {pattern: "The {r} is unplugged.", remove: ["is_plugged_in({r})"]}
  - {pattern: "In the {r}, you see nothing.", remove: ["at(_,{r})"]}
  - pattern: "In the {r}, you see {items}."
    lists: [items]
    remove: ["at(_,{r})"]
    add: ["at({items},{r})"]
    static: ["object({items})"]
  - {pattern: "On the {r}, you see nothing.", remove: ["at(_,{r})"]}
  - pattern: "On the {r}, you see {items}."
    lists: [items]
    remove: ["at(_,{r})"]
    add: ["at({items},{r})"]
    static: ["object({items})"]
  - {pattern: "The {o} is hot.", add: ["is_hot({o})"]}
  - {pattern: "The {o} is no longer hot.", remove: ["is_hot({o})"]}
  - {pattern: "The {o} is cold.", add: ["is_cool({o})"]}
  - {pattern: "The {o} is no longer cold.", remove: ["is_cool({o})"]}
  - {pattern: "The {o} is clean.", add: ["is_clean({o})"]}
  - {pattern: "The {o} is dirty.", remove: ["is_clean({o})"]}
  - {pattern: "The {o} is sliced.", add: ["is_sliced({o})"]}
  - {pattern: "The {o} is in one piece.", remove: ["is_sliced({o})"]}
  - {pattern: "The {l} is on.", add: ["is_on({l})"]}
  - {pattern: "The {l} is off.", remove: ["is_on({l})"]}
  # visible properties
  - {pattern: "These are objects: {xs}.", lists: [xs], static: ["object({xs})"]}
  - {pattern: "These can be picked up: {xs}.", lists: [xs], static: ["pickupable({xs})"]}
  - {pattern: "These can be heated: {xs}.", lists: [xs], static: ["heatable({xs})"]}
  - {pattern: "These can be cooled: {xs}.", lists: [xs], static: ["coolable({xs})"]}
  - {pattern: "These can be cleaned: {xs}.", lists: [xs], static: ["cleanable({xs})"]}
  - {pattern: "These can be sliced: {xs}.", lists: [xs], static: ["sliceable({xs})"]}
  - {pattern: "These can be switched on: {xs}.", lists: [xs], static: ["toggleable({xs})"]}
  - {pattern: "These are sharp: {xs}.", lists: [xs], static: ["sharp({xs})"]}
  - {pattern: "These can be opened: {xs}.", lists: [xs], static: ["openable({xs})"]}
  - {pattern: "These hold things inside: {xs}.", lists: [xs], static: ["container({xs})"]}
  - {pattern: "These have a power plug: {xs}.", lists: [xs], static: ["pluggable({xs})"]}
  - {pattern: "These can heat things: {xs}.", lists: [xs], static: ["can_heat({xs})"]}
  - {pattern: "These can cool things: {xs}.", lists: [xs], static: ["can_cool({xs})"]}
  - {pattern: "These can wash things: {xs}.", lists: [xs], static: ["can_clean({xs})"]}
  # spatial relations between receptacles
  - {pattern: "The {a} is above the {b}.", static: ["above({a},{b})"]}
  - {pattern: "The {a} is next to the {b}.", static: ["next_to({a},{b})"]}

ignore:
  - "You are in the middle of a room\\."
  - "Your (?:new )?task is to: .*"

actions:
  - {pattern: "go to {r}", atom: "go_to({r})"}
  - {pattern: "open {r}", atom: "open({r})"}
  - {pattern: "close {r}", atom: "close({r})"}
  - {pattern: "unlock {r}", atom: "unlock({r})"}
  - {pattern: "plug in {r}", atom: "plug_in({r})"}
  - {pattern: "take {o} from {r}", atom: "pick_up({o},{r})"}
  - {pattern: "put {o} in/on {r}", atom: "put({o},{r})"}
  - {pattern: "put {o} in {r}", atom: "put({o},{r})"}
  - {pattern: "put {o} on {r}", atom: "put({o},{r})"}
  - {pattern: "heat {o} with {r}", atom: "heat({o},{r})"}
  - {pattern: "cool {o} with {r}", atom: "cool({o},{r})"}
  - {pattern: "clean {o} with {r}", atom: "clean({o},{r})"}
  - {pattern: "slice {o} with {k} at {r}", atom: "slice({o},{k},{r})"}
  - {pattern: "turn on {l} at {r}", atom: "toggle_on({l},{r})"}
  - {pattern: "turn off {l} at {r}", atom: "toggle_off({l},{r})"}
  - {pattern: "examine {o}", atom: "examine({o})"}
  - {pattern: "inspect {r}", atom: "inspect({r})"}

instructions:   # most specific first: the first pattern that matches wins
  - {pattern: "Put the {o} and the {o2} in the {r}.", goal: ["at({o},{r})", "at({o2},{r})"]}
  - {pattern: "Find the {o} and the {o2} and put them on the {r}.", goal: ["at({o},{r})", "at({o2},{r})"]}
  - {pattern: "Place both the {o} and the {o2} on the {r}.", goal: ["at({o},{r})", "at({o2},{r})"]}
  - {pattern: "Heat the {o} and put it in the {r}.", goal: ["is_hot({o})", "at({o},{r})"]}
  - {pattern: "Put a hot {o} in the {r}.", goal: ["is_hot({o})", "at({o},{r})"]}
  - {pattern: "Warm up the {o}, then place it on the {r}.", goal: ["is_hot({o})", "at({o},{r})"]}
  - {pattern: "Place the heated {o} on the {r}.", goal: ["is_hot({o})", "at({o},{r})"]}
  - {pattern: "Cool the {o} and put it in the {r}.", goal: ["is_cool({o})", "at({o},{r})"]}
  - {pattern: "Chill the {o} and place it on the {r}.", goal: ["is_cool({o})", "at({o},{r})"]}
  - {pattern: "Put a cold {o} in the {r}.", goal: ["is_cool({o})", "at({o},{r})"]}
  - {pattern: "Place the chilled {o} on the {r}.", goal: ["is_cool({o})", "at({o},{r})"]}
  - {pattern: "Clean the {o} and put it in the {r}.", goal: ["is_clean({o})", "at({o},{r})"]}
  - {pattern: "Wash the {o} and place it on the {r}.", goal: ["is_clean({o})", "at({o},{r})"]}
  - {pattern: "Put a clean {o} in the {r}.", goal: ["is_clean({o})", "at({o},{r})"]}
  - {pattern: "Rinse off the {o}, then set it on the {r}.", goal: ["is_clean({o})", "at({o},{r})"]}
  - {pattern: "Examine the {o} under the {l}.", goal: ["holding({o})", "is_on({l})"]}
  - {pattern: "Look at the {o} in the light of the {l}.", goal: ["holding({o})", "is_on({l})"]}
  - {pattern: "Inspect the {o} using the {l}.", goal: ["holding({o})", "is_on({l})"]}
  - {pattern: "Hold the {o} and turn on the {l}.", goal: ["holding({o})", "is_on({l})"]}
  - {pattern: "Put the {o} in the {r}.", goal: ["at({o},{r})"]}
  - {pattern: "Place the {o} on the {r}.", goal: ["at({o},{r})"]}
  - {pattern: "Move the {o} to the {r}.", goal: ["at({o},{r})"]}
  - {pattern: "Find the {o} and put it in the {r}.", goal: ["at({o},{r})"]}
  - {pattern: "Bring the {o} over to the {r}.", goal: ["at({o},{r})"]}

render:
  articles: true
  intro: "You are in the middle of a room."
  task: "Your task is to: {instruction}"
  new_task: "Your new task is to: {instruction}"
  describe:
    - "Looking quickly around you, you see {rs}."
    - "You are holding the {o}."
    - "Your hands are empty."
    - "The {r} is closed."
    - "The {r} is open."
    - "The {r} is locked."
    - "The {r} is unlocked."
    - "The {r} is plugged in."
    - "The {r} is unplugged."
    - "In the {r}, you see {items}."
    - "On the {r}, you see {items}."
    - "In the {r}, you see nothing."
    - "On the {r}, you see nothing."
    - "The {o} is hot."
    - "The {o} is no longer hot."
    - "The {o} is cold."
    - "The {o} is no longer cold."
    - "The {o} is clean."
    - "The {o} is dirty."
    - "The {o} is sliced."
    - "The {o} is in one piece."
    - "The {l} is on."
    - "The {l} is off."
    - "These can be picked up: {xs}."
    - "These can be heated: {xs}."
    - "These can be cooled: {xs}."
    - "These can be cleaned: {xs}."
    - "These can be sliced: {xs}."
    - "These can be switched on: {xs}."
    - "These are sharp: {xs}."
    - "These can be opened: {xs}."
    - "These hold things inside: {xs}."
    - "These have a power plug: {xs}."
    - "These can heat things: {xs}."
    - "These can cool things: {xs}."
    - "These can wash things: {xs}."
    - "The {a} is above the {b}."
    - "The {a} is next to the {b}."
    - "These are objects: {xs}."   # partial observability: a thing in sight that is nowhere (held)
  conditions:
    "In the {r}, you see {items}.": ["container({r})"]
    "In the {r}, you see nothing.": ["container({r})"]
    "The {r} is open.": ["openable({r})"]
    "The {o} is dirty.": ["cleanable({o})"]
  outcomes:
    go_to:
      say: "You arrive at the {r}."
      also: [["The {r} is closed.", "The {r} is open."], ["The {r} is locked."],
             ["In the {r}, you see {items}.", "On the {r}, you see {items}.",
              "In the {r}, you see nothing.", "On the {r}, you see nothing."]]
    open:
      say: "You open the {r}."
      also: [["In the {r}, you see {items}.", "In the {r}, you see nothing."]]
    close: "You close the {r}."
    unlock: "You unlock the {r}."
    plug_in: "You plug in the {r}."
    pick_up: "You pick up the {o} from the {r}."
    put: "You put the {o} in/on the {r}."
    heat: "You heat the {o} using the {r}."
    cool: "You cool the {o} using the {r}."
    clean: "You clean the {o} using the {r}."
    slice: "You slice the {o} with the {k}."
    toggle_on: "You turn on the {l}."
    toggle_off: "You turn off the {l}."
    examine:
      say: "You examine the {o}."
      also: [["The {o} is hot."], ["The {o} is cold."], ["The {o} is clean.", "The {o} is dirty."], ["The {o} is sliced."]]
    inspect:
      say: "You inspect the {r}."
      also: [["The {r} is closed.", "The {r} is open."],
             ["In the {r}, you see {items}.", "On the {r}, you see {items}.",
              "In the {r}, you see nothing.", "On the {r}, you see nothing."]]
    drift_move: "Someone moved the {o} from the {from} to the {to}."
    drift_close: "The {r} swings shut."
    drift_switch_off: "The {l} switches off by itself."
