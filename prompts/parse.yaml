# Prompts for the LLM semantic parser (Φ_sem, paper §3.2 "Semantic parser"): `episode` reads a whole
# episode (or MAX_STEPS_PER_REQUEST steps of it) in one request and answers with each observation's
# changes, `state` one observation (the agent).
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

  For every observation, list only what it changes in the state before it: an atom that becomes
  true on its own line, an atom that stops being true on a line that starts with "-" (e.g.
  "-holding(mug_1)"), a static fact that never changes (types, properties) on a line that starts
  with "static ". Leave out what stays as it was; an observation that changes nothing has no lines.
  For every action, give its one ground action atom. Answer in one ```asp code block with a header
  line before each part, exactly `% observation N` or `% action N` with the numbers above.
