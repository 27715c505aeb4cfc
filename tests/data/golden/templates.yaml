# A small household template file for the parser tests.
observations:
  - pattern: "You are at the {r}."
    remove: ["robot_at(_)"]
    add: ["robot_at({r})"]
  - pattern: "On the {r}, you see nothing."
    remove: ["at(_,{r})"]
  - pattern: "On the {r}, you see {items}."
    lists: [items]
    remove: ["at(_,{r})"]
    add: ["at({items},{r})"]
  - pattern: "The {r} is closed."
    remove: ["opened({r})"]
    static: ["openable({r})"]
  - pattern: "The {r} is open."
    add: ["opened({r})"]
    static: ["openable({r})"]
  - pattern: "You pick up the {o} from the {r}."
    remove: ["at({o},{r})"]
    add: ["holding({o})"]
  - pattern: "You open the {r}."
actions:
  - pattern: "take {o} from {r}"
    atom: "pick_up({o},{r})"
  - pattern: "put {o} in {r}"
    atom: "put({o},{r})"
  - pattern: "open {r}"
    atom: "open({r})"
instructions:
  - pattern: "Put the {o} in the {r}."
    goal: ["at({o},{r})"]
  - pattern: "Chill the {o}."
    goal: ["is_cool({o})"]
  - pattern: "Open the {r}."
    goal: ["opened({r})"]
