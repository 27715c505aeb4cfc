% Gripper in DESIGN.md conventions, with S as the time variable and a precondition written as a
% conjunction (no single negated literal), so the planner must not rely on the variable being named T.
% Fluents: at_robby(R), at(B,R), free(G), carry(B,G). Statics: room(R), ball(B), gripper(G).

:- action(move(From,To),S), not holds(at_robby(From),S).
:- action(move(From,To),S), not room(To).
:- action(move(From,To),S), From = To.
holds(at_robby(To),S+1) :- action(move(From,To),S).
-holds(at_robby(From),S+1) :- action(move(From,To),S).

:- action(pick(B,R,G),S), not holds(at(B,R),S).
:- action(pick(B,R,G),S), not holds(at_robby(R),S).
:- action(pick(B,R,G),S), not holds(free(G),S).
:- action(pick(B,R,G),S), not ball(B).
holds(carry(B,G),S+1) :- action(pick(B,R,G),S).
-holds(at(B,R),S+1) :- action(pick(B,R,G),S).
-holds(free(G),S+1) :- action(pick(B,R,G),S).

:- action(drop(B,R,G),S), not holds(carry(B,G),S).
:- action(drop(B,R,G),S), not holds(at_robby(R),S).
holds(at(B,R),S+1) :- action(drop(B,R,G),S).
holds(free(G),S+1) :- action(drop(B,R,G),S).
-holds(carry(B,G),S+1) :- action(drop(B,R,G),S).
