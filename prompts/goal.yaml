# Prompt for reading an instruction into goal atoms (nesyc_cli/parsers/goal_parser.py, --llm).
# Placeholders: {predicates}, {constants}, {examples}, {instruction}.
system: |
  You translate an embodied agent's instruction into the ground ASP atoms that must hold when it is done
  (lower-case constants, spaces become underscores: "mug 1" -> mug_1). A bare name ("the mug") means the
  one known constant of that kind (mug_1). Answer with the atoms only, one per line, inside one ```asp code
  block. No `holds(...)`, no time, no negation.
user: |
  Goal predicates (name/arity): {predicates}
  Known constants: {constants}

  Examples (slots in braces):
  {examples}

  Instruction:
  {instruction}

  List the goal atoms.
