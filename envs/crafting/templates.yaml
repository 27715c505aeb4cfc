# crafting: observation, command and instruction templates (nesyc_cli/parsers/template.py),
# and the `render` section the environment writes its observations with (nesyc_cli/envs/render.py).
observations:
  - pattern: "The world is a grid of locations {ls}."
    lists: [ls]
    static: ["static({ls})"]
  - {pattern: "You are the agent {a}.", static: ["agent({a})"]}
  # outcomes of commands
  - {pattern: "You move from {from} to {to}.", remove: ["agentat({from})"], add: ["agentat({to})"]}
  - {pattern: "You pick {o} from {l}.", remove: ["at({o},{l})"], add: ["inventory({o})"]}
  - {pattern: "You equip {o}.", remove: ["inventory({o})", "handsfree(_)"], add: ["equipped({o},steve)"]}
  - {pattern: "You recall {o} to your inventory.", remove: ["equipped({o},_)"], add: ["inventory({o})", "handsfree(steve)"]}
  - {pattern: "You craft planks {o} from {log}.", remove: ["hypothetical({o})", "islog({log})", "inventory({log})"], add: ["isplanks({o})", "inventory({o})"]}
  # outcomes of exogenous events
  - {pattern: "A gust of wind carries {o} from {from} to {to}.", remove: ["at({o},{from})"], add: ["at({o},{to})"]}
  - {pattern: "The {o} slips back into your inventory.", remove: ["equipped({o},_)"], add: ["inventory({o})", "handsfree(steve)"]}
  # states
  - {pattern: "You are at {l}.", remove: ["agentat(_)"], add: ["agentat({l})"]}
  - {pattern: "Your hands are free.", add: ["handsfree(steve)"]}
  - {pattern: "Your hands are busy.", remove: ["handsfree(steve)"]}
  - {pattern: "Nothing is at {l}.", remove: ["at(_,{l})"]}
  - {pattern: "At {l}, there is {os}.", lists: [os], remove: ["at(_,{l})"], add: ["at({os},{l})"], static: ["moveable({os})"]}
  - {pattern: "Your inventory holds {os}.", lists: [os], add: ["inventory({os})"], static: ["moveable({os})"]}
  - {pattern: "Your inventory is empty.", remove: ["inventory(_)"]}
  - {pattern: "{o} is no longer in your inventory.", remove: ["inventory({o})"]}
  - {pattern: "You have {o} equipped.", add: ["equipped({o},steve)"]}
  - {pattern: "{o} is no longer equipped.", remove: ["equipped({o},_)"]}
  - {pattern: "Not crafted yet: {os}.", lists: [os], add: ["hypothetical({os})"], static: ["moveable({os})"]}
  - {pattern: "{o} is no longer hypothetical.", remove: ["hypothetical({o})"]}
  - {pattern: "Grass: {os}.", lists: [os], static: ["isgrass({os})"]}
  - {pattern: "Logs: {os}.", lists: [os], add: ["islog({os})"]}
  - {pattern: "{o} is no longer a log.", remove: ["islog({o})"]}
  - {pattern: "Planks: {os}.", lists: [os], add: ["isplanks({os})"]}
  - {pattern: "{o} is no longer planks.", remove: ["isplanks({o})"]}

ignore:
  - "Your (?:new )?task is to: .*"

actions:
  - {pattern: "move from {from} to {to}", atom: "move(steve,{from},{to})"}
  - {pattern: "pick {o} from {l}", atom: "pick(steve,{o},{l})"}
  - {pattern: "equip {o}", atom: "equip(steve,{o})"}
  - {pattern: "recall {o}", atom: "recall(steve,{o})"}
  - {pattern: "craft planks {o} from {log}", atom: "craftplank(steve,{o},{log})"}

instructions:
  - {pattern: "Move to {l} and equip {o}.", goal: ["agentat({l})", "equipped({o},steve)"]}
  - {pattern: "Go to {l}, then equip {o}.", goal: ["agentat({l})", "equipped({o},steve)"]}
  - {pattern: "Equip {o} and end up at {l}.", goal: ["agentat({l})", "equipped({o},steve)"]}
  - {pattern: "Collect {o} and move to {l}.", goal: ["inventory({o})", "agentat({l})"]}
  - {pattern: "Gather {o}, then head to {l}.", goal: ["inventory({o})", "agentat({l})"]}
  - {pattern: "Get {o} into your inventory and walk to {l}.", goal: ["inventory({o})", "agentat({l})"]}
  - {pattern: "Move to {l} and store {o} in the inventory.", goal: ["agentat({l})", "inventory({o})"]}
  - {pattern: "Head over to {l} with {o} in your inventory.", goal: ["agentat({l})", "inventory({o})"]}
  - {pattern: "End up at {l} carrying {o}.", goal: ["agentat({l})", "inventory({o})"]}
  - {pattern: "Craft planks from {n} and equip them.", goal: ["isplanks({n})", "equipped({n},steve)"]}
  - {pattern: "Turn {n} into planks and hold them ready.", goal: ["isplanks({n})", "equipped({n},steve)"]}
  - {pattern: "Make planks out of {n} and equip the result.", goal: ["isplanks({n})", "equipped({n},steve)"]}
  - {pattern: "Craft planks from {n} and store them in the inventory.", goal: ["isplanks({n})", "inventory({n})"]}
  - {pattern: "Turn {n} into planks and keep them in your inventory.", goal: ["isplanks({n})", "inventory({n})"]}
  - {pattern: "Make planks out of {n} and stash them.", goal: ["isplanks({n})", "inventory({n})"]}
  - {pattern: "Equip {o} and store {o2} in the inventory.", goal: ["equipped({o},steve)", "inventory({o2})"]}
  - {pattern: "Hold {o} ready and pick up {o2}.", goal: ["equipped({o},steve)", "inventory({o2})"]}
  - {pattern: "Get {o2} into your inventory while equipping {o}.", goal: ["equipped({o},steve)", "inventory({o2})"]}

render:
  articles: false
  task: "Your task is to: {instruction}"
  new_task: "Your new task is to: {instruction}"
  describe:
    - "The world is a grid of locations {ls}."
    - "You are the agent {a}."
    - "You are at {l}."
    - "Your hands are free."
    - "Your hands are busy."
    - "At {l}, there is {os}."
    - "Nothing is at {l}."
    - "Your inventory holds {os}."
    - "{o} is no longer in your inventory."
    - "You have {o} equipped."
    - "{o} is no longer equipped."
    - "Not crafted yet: {os}."
    - "{o} is no longer hypothetical."
    - "Grass: {os}."
    - "Logs: {os}."
    - "{o} is no longer a log."
    - "Planks: {os}."
    - "{o} is no longer planks."
  outcomes:
    move: "You move from {from} to {to}."
    pick: "You pick {o} from {l}."
    equip: "You equip {o}."
    recall: "You recall {o} to your inventory."
    craftplank: "You craft planks {o} from {log}."
    ev_drift: "A gust of wind carries {o} from {from} to {to}."
    ev_unequip: "The {o} slips back into your inventory."
