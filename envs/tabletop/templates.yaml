# Observation, action and instruction templates of the PyBullet tabletop (nesyc_cli/parsers/template.py).
# nesyc_cli/envs/tabletop/text.py writes exactly these sentences; tests/test_tabletop.py checks that the
# parser rebuilds info["facts"] and info["statics"] from them, step by step.
failure:
  - "Nothing happens."
  - "The grasp fails."
  - "The placement fails."
  - "The move fails."
  - "The rotation fails."
  - "The gripper stays closed."
ignore:
  - "Your task is to: .*"
  - "Your new task is to: .*"
observations:
  # ---- the scene: statics
  - pattern: "You control a robot arm with a two-finger gripper at a table."
  - {pattern: "Your grips are {items}.", lists: [items], static: ["grip({items})"]}
  - {pattern: "The gentle grips are {items}.", lists: [items], static: ["gentle_grip({items})"]}
  - {pattern: "The firm grips are {items}.", lists: [items], static: ["firm_grip({items})"]}
  - {pattern: "The strong grips are {items}.", lists: [items], static: ["strong_grip({items})"]}
  - {pattern: "The strongest grips are {items}.", lists: [items], static: ["max_grip({items})"]}
  - {pattern: "You see these cubes: {items}.", lists: [items], static: ["cube({items})", "object({items})"]}
  - {pattern: "You see these blocks: {items}.", lists: [items], static: ["block({items})", "object({items})"]}
  - {pattern: "You see these boxes: {items}.", lists: [items], static: ["box({items})", "object({items})"]}
  - {pattern: "You see these cups: {items}.", lists: [items], static: ["cup({items})", "object({items})"]}
  - {pattern: "You see these tiles: {items}.", lists: [items], static: ["tile({items})", "object({items})"]}
  - {pattern: "You see these discs: {items}.", lists: [items], static: ["disc({items})", "object({items})"]}
  - {pattern: "You see these pegs: {items}.", lists: [items], static: ["peg({items})"]}
  - {pattern: "You see these trays: {items}.", lists: [items], static: ["tray({items})", "receptacle({items})"]}
  - {pattern: "You see these bins: {items}.", lists: [items], static: ["bin({items})", "receptacle({items})"]}
  - {pattern: "The small objects are {items}.", lists: [items], static: ["small({items})"]}
  - {pattern: "The medium-sized objects are {items}.", lists: [items], static: ["medium({items})"]}
  - {pattern: "The large objects are {items}.", lists: [items], static: ["large({items})"]}
  - {pattern: "The light objects are {items}.", lists: [items], static: ["light({items})"]}
  - {pattern: "The heavy objects are {items}.", lists: [items], static: ["heavy({items})"]}
  - {pattern: "The very heavy objects are {items}.", lists: [items], static: ["very_heavy({items})"]}
  - {pattern: "The fragile objects are {items}.", lists: [items], static: ["fragile({items})"]}
  - {pattern: "The round objects are {items}.", lists: [items], static: ["round({items})"]}
  - {pattern: "The thin objects are {items}.", lists: [items], static: ["thin({items})"]}
  - {pattern: "The pieces of the Tower of Hanoi are {items}.", lists: [items], static: ["piece({items})"]}
  - {pattern: "The {o} is smaller than {items}.", lists: [items], static: ["smaller({o},{items})"]}
  # ---- the scene: fluents
  - {pattern: "On the {s}, you see {items}.", lists: [items], add: ["on({items},{s})"]}
  - {pattern: "In the {r}, you see {items}.", lists: [items], add: ["in({items},{r})"]}
  - {pattern: "Nothing is on {items}.", lists: [items], add: ["clear({items})"]}
  - {pattern: "The gripper is open.", add: ["gripper_open"]}
  - {pattern: "The gripper is closed.", remove: ["gripper_open"]}
  - {pattern: "The gripper is turned.", add: ["gripper_turned"]}
  - {pattern: "The arm is in its default pose.", add: ["at_home"]}
  - {pattern: "You are holding the {o}.", add: ["holding({o})"]}
  - {pattern: "The gripper is above the {x}.", add: ["gripper_above({x})"]}
  # ---- changes since the last observation
  - {pattern: "The gripper is now open.", add: ["gripper_open"]}
  - {pattern: "The gripper is now closed.", remove: ["gripper_open"]}
  - {pattern: "The gripper is now turned.", add: ["gripper_turned"]}
  - {pattern: "The gripper is now straight.", remove: ["gripper_turned"]}
  - {pattern: "The gripper is now above the {x}.", add: ["gripper_above({x})"]}
  - {pattern: "The gripper is no longer above the {x}.", remove: ["gripper_above({x})"]}
  - {pattern: "The arm is now in its default pose.", add: ["at_home"]}
  - {pattern: "The arm has left its default pose.", remove: ["at_home"]}
  - {pattern: "You are now holding the {o}.", add: ["holding({o})"]}
  - {pattern: "You are no longer holding the {o}.", remove: ["holding({o})"]}
  - {pattern: "The {o} is now on the {s}.", add: ["on({o},{s})"]}
  - {pattern: "The {o} is no longer on the {s}.", remove: ["on({o},{s})"]}
  - {pattern: "The {o} is now in the {r}.", add: ["in({o},{r})"]}
  - {pattern: "The {o} is no longer in the {r}.", remove: ["in({o},{r})"]}
  - {pattern: "The {o} is now clear.", add: ["clear({o})"]}
  - {pattern: "The {o} is no longer clear.", remove: ["clear({o})"]}
  - {pattern: "The {o} is now broken.", add: ["broken({o})"]}
  - {pattern: "The {o} is no longer broken.", remove: ["broken({o})"]}
  - {pattern: "The {o} is broken.", add: ["broken({o})"]}
  - {pattern: "The {o} has now fallen over.", add: ["tilted({o})"]}
  - {pattern: "The {o} is now upright.", remove: ["tilted({o})"]}
  - {pattern: "The {o} has fallen over.", add: ["tilted({o})"]}
  # ---- outcomes, reasons and events (they carry no facts; the change sentences do)
  - pattern: "You grasp the {o} with the {g} grip."
  - pattern: "You move the gripper above the {x}."
  - pattern: "You place the {o} at the {x}."
  - pattern: "You open the gripper."
  - pattern: "You move the arm back to its default pose."
  - pattern: "You rotate the gripper {d} by {n} degrees."
  - pattern: "Something lies on the {o}."
  - pattern: "Something lies on the {x} already."
  - pattern: "The rules of the game forbid dropping a piece."
  - pattern: "The gripper is already holding something."
  - pattern: "The {o} falls out of the gripper on the way."
  - pattern: "The hand stops short of the {o}."
  - pattern: "The rules of the game let the {o} go only onto a peg or a larger piece."
  - pattern: "The rules of the game forbid putting the {o} on the smaller {x}."
  - pattern: "The {o} does not fit between the fingers."
  - pattern: "The fingers close on nothing."
  - pattern: "The {o} slips out of the gripper."
  - pattern: "The {o} gives way under the fingers."
  - pattern: "The {o} springs out of the fingers."
  - pattern: "You are not holding the {o}."
  - pattern: "The gripper holds the {x} itself."
  - pattern: "The {o} does not stay at the {x}."
  - pattern: "The arm cannot reach the {x}."
  - pattern: "The wrist cannot turn any further."
  - pattern: "Someone moves the {o}."
  - pattern: "Someone nudges the {o}."
actions:
  # The command is the atom itself; the display form ("grasp(red cube 1,focus)") is accepted too.
  - {pattern: "grasp({o},{g})", atom: "grasp({o},{g})"}
  - {pattern: "move_to({x})", atom: "move_to({x})"}
  - {pattern: "place({o},{x})", atom: "place({o},{x})"}
  - {pattern: "rotate({d},{n})", atom: "rotate({d},{n})"}
  - {pattern: "open_gripper", atom: "open_gripper"}
  - {pattern: "back_to_default_pose", atom: "back_to_default_pose"}
instructions:
  # pick & place
  - {pattern: "Put the {o} in the {r}.", goal: ["in({o},{r})"]}
  - {pattern: "Pick up the {o} and place it in the {r}.", goal: ["in({o},{r})"]}
  - {pattern: "Move the {o} into the {r}.", goal: ["in({o},{r})"]}
  - {pattern: "Could you put the {o} into the {r}?", goal: ["in({o},{r})"]}
  # clean up the desk
  - {pattern: "Clean up the desk: throw {cups} in the {r}.", lists: [cups], goal: ["in({cups},{r})"]}
  - {pattern: "Tidy the table by putting {cups} into the {r}.", lists: [cups], goal: ["in({cups},{r})"]}
  - {pattern: "Clear away the used cups, so {cups} end up in the {r}.", lists: [cups], goal: ["in({cups},{r})"]}
  # stack
  - {pattern: "Stack the {a} on the {b}, which goes on the {c}.", goal: ["on({a},{b})", "on({b},{c})"]}
  - {pattern: "Build a tower with the {c} at the bottom, the {b} in the middle and the {a} on top.",
     goal: ["on({a},{b})", "on({b},{c})"]}
  # Tower of Hanoi
  # The game's rule is part of the task: one piece at a time, only onto a peg or a larger piece.
  - {pattern: "Complete the Tower of Hanoi: move the tower of the {c}, the {b} and the {a} onto the {p}, one piece at a time and only onto a peg or a larger piece.",
     goal: ["on({c},{p})", "on({b},{c})", "on({a},{b})"]}
  - {pattern: "Solve the Tower of Hanoi by rebuilding it on the {p}, with the {c} at the bottom, then the {b}, then the {a}; a piece may only go onto a peg or a larger piece.",
     goal: ["on({c},{p})", "on({b},{c})", "on({a},{b})"]}
