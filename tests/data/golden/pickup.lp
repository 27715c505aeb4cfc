% A tiny household fragment in DESIGN.md conventions.
:- action(pick_up(O,L),T), not holds(at(O,L),T).
:- action(pick_up(O,L),T), holds(holding(X),T).
:- action(open(R),T), not openable(R).
holds(holding(O),T+1) :- action(pick_up(O,L),T).
-holds(at(O,L),T+1) :- action(pick_up(O,L),T).
holds(opened(R),T+1) :- action(open(R),T).
