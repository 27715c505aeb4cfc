# ProgPrompt (Singh et al. 2023) as the NeSyC paper runs it: appendix "Baselines", subsection
# "Neuro-symbolic approach" — a program written once, with assertions on the preconditions of its skills
# and predefined recovery actions (`assert(...) else: ...`), from expert knowledge in imperative form;
# no re-planning. Table 2 of the paper. Temperature 0. Used by nesyc_cli/baselines/methods.py
# (ProgPrompt).
# Placeholders: {skills}, {examples}, {observation}, {task}, {function}.
program:
  system: |
    You write Python-like robot programs. A program is one function whose body calls skills, one per
    line, with arguments written as atoms (mug_1 for "mug 1"). Before a skill whose precondition may not
    hold, write `assert(<fact>) else: <skill call>`: when the fact does not hold, the recovery call runs
    first. Write no loops and no other Python.
  user: |
    Skills, with their preconditions as assertions and their effects as comments:
    {skills}

    Example programs (the successful steps of earlier tasks):
    {examples}

    What the robot sees now:
    {observation}

    Task: {task}
    Complete the program:
    def {function}():
