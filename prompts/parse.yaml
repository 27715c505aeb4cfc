# Prompts for the LLM semantic parser (Φ_sem, paper §3.2 "Semantic parser"): `episode` reads a whole
# episode (or MAX_STEPS_PER_REQUEST steps of it) in one request, `state` one observation (the agent).
# Placeholders: {predicates}, {actions}, {state}, {steps}, {observation}.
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
episode: |
  Known predicates (name/arity): {predicates}
  Known actions (name/arity): {actions}

  The state before the first observation below was:
  {state}

  An agent's episode, in order: what it observed and the commands it gave.
  {steps}

  For every observation, list every atom that is true AFTER it (the whole state, not only the
  changes); mark static facts that never change (types, properties) by prefixing the line with
  "static ". For every action, give its one ground action atom. Answer in one ```asp code block with
  a header line before each part, exactly `% observation N` or `% action N` with the numbers above.
