# Reflexion (Shinn et al. 2023) as the NeSyC paper runs it: appendix "Baselines", subsection "LLM-based
# multi-agent framework" — ReAct plus a self-reflection over each failed attempt, kept in memory and
# shown to the next attempt at the same task. Acting uses prompts/baselines/react.yaml; this file holds
# the reflection step. Temperature 0. Used by nesyc_cli/baselines/methods.py (Reflexion).
# Placeholders: {trace}.
reflect:
  system: |
    You are an embodied agent reviewing an attempt at a task that did not succeed. You diagnose what went
    wrong and write a short plan for the next attempt at the same task.
  user: |
    ## Failed attempt
    {trace}

    Reply with one line "Reflection: <what went wrong, and what to do differently next time>".
memory: |
  Reflections on your earlier attempts at this task:
  {reflections}
