# The ablation planners of Table 5 ("Ablation study", paper §4.3) that replace the ASP solver in the
# task planner Ψ_plan, with the rules NeSyC learned: `w/o. ASP sol.` (naive prompting), `ASP sol. → CoT`
# (chain of thought, Wei et al. 2022) and `ASP sol. → SymbCoT` (the LLM as a symbolic reasoner, Xu et al.
# 2024: translate, plan, verify). Temperature 0. Used by nesyc_cli/baselines/planners.py.
# Placeholders: {rules}, {state}, {statics}, {goal}, {failed}.
naive:
  system: |
    You plan for an embodied agent. Answer with the plan only.
  user: |
    Action rules (ASP):
    {rules}
    State: {state}
    Static facts: {statics}
    Goal: {goal}
    Actions that just failed here: {failed}

    Write the plan as lines "Plan:" and then one ground action atom per line, e.g. go_to(shelf_1).
cot:
  system: |
    You plan for an embodied agent. Think step by step before you answer.
  user: |
    Action rules (ASP):
    {rules}
    State: {state}
    Static facts: {statics}
    Goal: {goal}
    Actions that just failed here: {failed}

    Let's think step by step about which actions reach the goal. Then write a line "Plan:" and one
    ground action atom per line, e.g. go_to(shelf_1).
symbcot:
  system: |
    You are a symbolic reasoner. You translate a planning problem into logic, derive a plan by applying
    the rules step by step, and verify each step against the rules before you answer.
  user: |
    Action rules (ASP; `:- action(A,T), ...` forbids A when the body holds, `holds(F,T+1) :- action(A,T)`
    adds F and `-holds(F,T+1) :- action(A,T)` deletes F):
    {rules}
    State: {state}
    Static facts: {statics}
    Goal: {goal}
    Actions that just failed here: {failed}

    1. Translate: list the goal atoms still false. 2. Plan: for each step, name the action and check
    every constraint of its rules against the current state, then apply its effects. 3. Verify: check
    that the final state holds the goal. Then write a line "Plan:" and one ground action atom per line.
