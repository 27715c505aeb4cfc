# ReAct (Yao et al. 2023) as the NeSyC paper runs it: appendix "Baselines", subsection "LLM-based
# multi-agent framework" — thoughts and actions alternate; task-agnostic experiences retrieved from the
# seed set instead of task-specific demonstrations; no expert knowledge. Temperature 0.
# Used by nesyc_cli/baselines/methods.py (ReAct).
# Placeholders: {commands}, {experiences}, {reflections}, {trace}.
act:
  system: |
    You are an embodied agent that interleaves reasoning and acting. At every turn you think about the
    task and what the last observation tells you, then you choose exactly one command to execute.
  user: |
    Commands you can execute (fill in the objects you see):
    {commands}

    Experiences from other tasks in similar places:
    {experiences}
    {reflections}
    ## Current task
    {trace}

    Reply with one line "Thought: <your reasoning>" and then one line "Action: <command>".
