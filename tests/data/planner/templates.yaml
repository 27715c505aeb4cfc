# A small template set for the planner tests (blocksworld commands and one instruction).
actions:
  - pattern: "pick up {x}"
    atom: "pick_up({x})"
  - pattern: "put down {x}"
    atom: "put_down({x})"
  - pattern: "stack {x} on {y}"
    atom: "stack({x},{y})"
  - pattern: "unstack {x} from {y}"
    atom: "unstack({x},{y})"
instructions:
  - pattern: "Build a tower of {x} on {y} on {z}."
    goal: ["on({x},{y})", "on({y},{z})"]
