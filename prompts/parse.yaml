# Prompt for the LLM semantic parser (Φ_sem, paper §3.2 "Semantic parser").
# Placeholders: {predicates}, {state}, {observation}, {command}, {actions}.
system: |
  You are a semantic parser for an embodied agent. You translate natural-language observations into
  ground ASP atoms (lower-case constants, spaces become underscores: "mug 1" -> mug_1).
  Answer with the atoms only, one per line, inside one ```asp code block. No `holds(...)`, no time.
state: |
  Known predicates (name/arity): {predicates}

  The state before this observation was:
  {state}

  Observation:
  {observation}

  List every atom that is true AFTER this observation (the whole state, not only the changes).
  Mark static facts that never change (types, properties) by prefixing the line with "static ".
action: |
  Known actions (name/arity): {actions}

  Translate this command into one ground action atom:
  {command}
