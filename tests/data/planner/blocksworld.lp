% Blocksworld, four operators, in DESIGN.md conventions (hand-written expert rules).
% Fluents: on(X,Y), ontable(X), clear(X), holding(X), handempty. Statics: block(X).

:- action(pick_up(X),T), not block(X).
:- action(pick_up(X),T), not holds(clear(X),T).
:- action(pick_up(X),T), not holds(ontable(X),T).
:- action(pick_up(X),T), not holds(handempty,T).
holds(holding(X),T+1) :- action(pick_up(X),T).
-holds(ontable(X),T+1) :- action(pick_up(X),T).
-holds(clear(X),T+1) :- action(pick_up(X),T).
-holds(handempty,T+1) :- action(pick_up(X),T).

:- action(put_down(X),T), not holds(holding(X),T).
holds(ontable(X),T+1) :- action(put_down(X),T).
holds(clear(X),T+1) :- action(put_down(X),T).
holds(handempty,T+1) :- action(put_down(X),T).
-holds(holding(X),T+1) :- action(put_down(X),T).

:- action(stack(X,Y),T), not block(Y).
:- action(stack(X,Y),T), not holds(holding(X),T).
:- action(stack(X,Y),T), not holds(clear(Y),T).
holds(on(X,Y),T+1) :- action(stack(X,Y),T).
holds(clear(X),T+1) :- action(stack(X,Y),T).
holds(handempty,T+1) :- action(stack(X,Y),T).
-holds(holding(X),T+1) :- action(stack(X,Y),T).
-holds(clear(Y),T+1) :- action(stack(X,Y),T).

:- action(unstack(X,Y),T), not holds(on(X,Y),T).
:- action(unstack(X,Y),T), not holds(clear(X),T).
:- action(unstack(X,Y),T), not holds(handempty,T).
holds(holding(X),T+1) :- action(unstack(X,Y),T).
holds(clear(Y),T+1) :- action(unstack(X,Y),T).
-holds(on(X,Y),T+1) :- action(unstack(X,Y),T).
-holds(clear(X),T+1) :- action(unstack(X,Y),T).
-holds(handempty,T+1) :- action(unstack(X,Y),T).
