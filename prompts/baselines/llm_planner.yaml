# LLM-planner (Song et al. 2023) as the NeSyC paper runs it: appendix "Baselines", subsection
# "LLM-based planning approach" — dynamic re-planning over task-agnostic experiences retrieved from the
# seed set (top-k 3 household/crafting, 5 virtualhome, 10 tabletop), temperature 0 (Table "Hyperparameter
# settings for LLM"). Used by nesyc_cli/baselines/methods.py (LLMPlanner).
# Placeholders: {commands}, {experiences}, {trace}.
plan:
  system: |
    You are the high-level planner of an embodied agent. You write a plan as a numbered list of commands
    that the agent executes one by one. When a command fails or the plan runs out before the task is
    done, you are asked again with everything that happened so far, and you re-plan from there.
  user: |
    Commands the agent can execute (fill in the objects you see):
    {commands}

    Experiences from other tasks in similar places (what was tried and what the world answered):
    {experiences}

    ## Current task
    {trace}

    Write the numbered plan of commands that completes the task from here, one command per line
    ("1. <command>"), and nothing else.
