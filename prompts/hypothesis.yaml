# Prompts of the LLM hypothesis generator (paper appendix C.3, Prompt 1 and Prompt 2; the repair turn
# follows Prompt 2 in the same conversation). `simple` is Table 5's "w/o l_sub" (tab:ana:ab): l_sub, the
# subsumption CoT that derives the background knowledge (prompt 1) and orders rules by θ-subsumption, is
# # replaced by one plain request; the previous hypothesis and the feedback (Algorithm 1) stay.
# Placeholders: {predicates}, {examples}, {max_rules}, {previous}, {score}, {feedback},
# {background_knowledge}, {target}, {errors}.
system: |
  You are an inductive logic programming agent using Answer Set Programming (clingo).
lfi_concept: |
  Learning from Interpretations (LFI) concept:
  1. Background Knowledge (B):
     father(henry,bill). father(alan,betsy). father(alan,benny).
     mother(beth,bill). mother(ann,betsy). mother(alice,benny).
  2. Positive Examples (E+):
     e1 = {carrier(alan), carrier(ann), carrier(betsy)}
     e2 = {carrier(benny), carrier(alan), carrier(alice)}
  3. Negative Example (E-):
     e3 = {carrier(henry), carrier(beth)}
  4. Hypothesis Space (H):
     h1 = carrier(X) :- mother(Y,X), carrier(Y), father(Z,X), carrier(Z).
     h2 = carrier(X) :- mother(Y,X), father(Z,X).
  LFI problem: find a hypothesis H such that e1 and e2 are models of H ∪ B and e3 is not.
  θ-subsumption: a clause C subsumes D when some substitution θ makes Cθ a subset of D; the more
  general clause (fewer conditions) is preferred when it still rejects every negative example.
background: |
  Task: proceed with the inductive logic programming process. Generate the background knowledge
  (plain-language facts about the domain that explain when the action succeeds or fails).

  {lfi_concept}
  Predicates:
  {predicates}

  Instructions:
  1. Read the LFI description above.
  2. Use only the predicates and parameter descriptions provided.
  3. Write the background knowledge that a hypothesis about these positive/negative examples can use,
     as short numbered statements.
  4. Where a statement defines a new property of objects from the static predicates, also write it as
     an ASP rule, at most {max_rules} rules in one ```asp code block, e.g. `portable(X) :- pickupable(X).`
     Such rules use only static predicates (no holds, no action, no time) and define new names only.

  Positive/Negative examples:
  {examples}

  Make background knowledge.
hypothesis: |
  Task: proceed with the inductive logic programming process. Find a hypothesis based on learning
  from interpretations.

  ASP rule formats:
  - A precondition is an integrity constraint that forbids the action when its body holds:
      :- action(pick_up(O,L),T), not holds(at(O,L),T).
      :- action(pick_up(O,L),T), holds(holding(X),T).
  - An effect rule says what the action makes true (add) or false (delete) at T+1:
      holds(holding(O),T+1) :- action(pick_up(O,L),T).
      -holds(at(O,L),T+1) :- action(pick_up(O,L),T).
  - Fluents are written holds(F,T); static facts carry no time, e.g. openable(L).
  - Every variable must also occur in a positive body literal. `not` marks a condition that must hold.

  {lfi_concept}
  Predicates:
  {predicates}

  Previous hypothesis for the target action:
  {previous}

  Its score: {score}

  Feedback on the previous hypothesis:
  {feedback}

  Instructions:
  1. Carefully read the ASP and LFI descriptions. Write preconditions in the constraint format and
     effects in the effect format.
  2. Use only the predicates and parameter descriptions provided.
  3. Apply θ-subsumption to order the rules from general to specific.
  4. Think of generalized rules that admit the positive examples, using the background knowledge,
     while excluding the negative ones; incorporate the feedback.
  5. Generate the most general rules, keeping the good rules of the previous hypothesis. Put all rules
     in one ```asp code block.

  Positive/Negative examples:
  {examples}

  Background knowledge:
  {background_knowledge}

  Target action predicate:
  {target}

  Make generalized rules.
repair: |
  Some of your rules cannot be used:
  {errors}
  Rewrite all rules for {target} so that clingo accepts them and they use only the predicates listed
  above, with their arities. Put all rules in one ```asp code block.
simple: |
  Write ASP rules (clingo) for the action below from the examples.

  ASP rule formats:
  - A precondition is an integrity constraint that forbids the action when its body holds:
      :- action(pick_up(O,L),T), not holds(at(O,L),T).
  - An effect rule says what the action makes true (add) or false (delete) at T+1:
      holds(holding(O),T+1) :- action(pick_up(O,L),T).
      -holds(at(O,L),T+1) :- action(pick_up(O,L),T).
  - Fluents are written holds(F,T); static facts carry no time, e.g. openable(L).

  Predicates:
  {predicates}

  Previous hypothesis for the target action:
  {previous}

  Its score: {score}

  Feedback on the previous hypothesis:
  {feedback}

  Positive/Negative examples:
  {examples}

  Target action predicate:
  {target}

  Put all rules in one ```asp code block.
