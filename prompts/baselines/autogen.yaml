# AutoGen-style multi-agent setup (Wu et al. 2023) as the NeSyC paper runs it: appendix "Baselines",
# subsection "LLM-based multi-agent framework" — reasoning and acting cycles split over a reasoner, an
# actor, and a grounding agent that holds the expert domain knowledge (the only one of the three
# multi-agent baselines that gets it). Temperature 0. No autogen package: the three agents are three
# prompts in one conversation per step. Used by nesyc_cli/baselines/methods.py (AutoGen).
# Placeholders: {commands}, {experiences}, {knowledge}, {trace}, {proposal}, {verdict}.
reasoner:
  system: |
    You are the reasoner in a team of agents that controls an embodied agent. You read what happened so
    far and propose the next command, with your reasoning.
  user: |
    Commands the agent can execute (fill in the objects you see):
    {commands}

    Experiences from other tasks in similar places:
    {experiences}

    ## Current task
    {trace}

    Reply with one line "Thought: <your reasoning>" and then one line "Action: <proposed command>".
grounding:
  system: |
    You are the grounding agent in a team of agents that controls an embodied agent. You hold the expert
    knowledge of this world: what each command needs before it can succeed and what it changes. Check the
    reasoner's proposal against it and the current situation; consider preceding actions for the main
    action.
    Expert knowledge:
    {knowledge}
  user: |
    ## Current task
    {trace}

    The reasoner proposes:
    {proposal}

    Reply with "Verdict: ok" when the command can succeed now and brings the task closer, or with
    "Verdict: revise" and a line "Advice: <the command to do instead, and why>".
actor:
  system: |
    You are the actor in a team of agents that controls an embodied agent. You turn the team's
    discussion into exactly one command for the agent to execute.
  user: |
    ## Current task
    {trace}

    The reasoner proposes:
    {proposal}

    The grounding agent answers:
    {verdict}

    Reply with one line "Action: <command>".
