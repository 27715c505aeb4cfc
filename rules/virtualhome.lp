% ground truth of virtualhome (static setting, seed 0)

:- action(close(X),T), holds(closed(X),T).
:- action(close(X),T), not can_open(X).
:- action(close(X),T), not holds(close_to(X),T).
:- action(close(X),T), not object(X).
holds(closed(X),T+1) :- action(close(X),T).
-holds(close_to(Y),T+1) :- action(close(X),T), object(Y), holds(inside(Y,X),T).
:- action(drink(X),T), not drinkable(X).
:- action(drink(X),T), not holds(holding(X),T).
:- action(drink(X),T), not object(X).
holds(dirty(X),T+1) :- action(drink(X),T).
:- action(grab(X),T), holds(sitting,T).
:- action(grab(X),T), not grabbable(X).
:- action(grab(X),T), not holds(close_to(X),T).
:- action(grab(X),T), not holds(hand_empty,T).
:- action(grab(X),T), not object(X).
holds(holding(X),T+1) :- action(grab(X),T).
-holds(hand_empty,T+1) :- action(grab(X),T).
-holds(inside(X,C),T+1) :- action(grab(X),T), object(C), holds(inside(X,C),T).
-holds(on(X,S),T+1) :- action(grab(X),T), object(S), holds(on(X,S),T).
:- action(look_at(X),T), not holds(close_to(X),T).
:- action(look_at(X),T), not lookable(X).
:- action(look_at(X),T), not object(X).
:- action(open(X),T), not can_open(X).
:- action(open(X),T), not holds(close_to(X),T).
:- action(open(X),T), not holds(closed(X),T).
:- action(open(X),T), not object(X).
holds(close_to(Y),T+1) :- action(open(X),T), object(Y), holds(inside(Y,X),T).
-holds(closed(X),T+1) :- action(open(X),T).
:- action(plug_in(X),T), holds(plugged_in(X),T).
:- action(plug_in(X),T), not has_plug(X).
:- action(plug_in(X),T), not holds(close_to(X),T).
:- action(plug_in(X),T), not object(X).
holds(plugged_in(X),T+1) :- action(plug_in(X),T).
:- action(put_back(X,S),T), not holds(close_to(S),T).
:- action(put_back(X,S),T), not holds(holding(X),T).
:- action(put_back(X,S),T), not object(S).
:- action(put_back(X,S),T), not object(X).
:- action(put_back(X,S),T), not surface(S).
holds(hand_empty,T+1) :- action(put_back(X,S),T).
holds(on(X,S),T+1) :- action(put_back(X,S),T).
-holds(holding(X),T+1) :- action(put_back(X,S),T).
:- action(put_in(X,C),T), holds(closed(C),T).
:- action(put_in(X,C),T), not container(C).
:- action(put_in(X,C),T), not holds(close_to(C),T).
:- action(put_in(X,C),T), not holds(holding(X),T).
:- action(put_in(X,C),T), not object(C).
:- action(put_in(X,C),T), not object(X).
holds(hand_empty,T+1) :- action(put_in(X,C),T).
holds(inside(X,C),T+1) :- action(put_in(X,C),T).
-holds(holding(X),T+1) :- action(put_in(X,C),T).
:- action(sit(S),T), holds(sitting,T).
:- action(sit(S),T), not holds(close_to(S),T).
:- action(sit(S),T), not object(S).
:- action(sit(S),T), not sittable(S).
holds(sitting,T+1) :- action(sit(S),T).
holds(sitting_on(S),T+1) :- action(sit(S),T).
:- action(stand_up,T), not holds(sitting,T).
-holds(sitting,T+1) :- action(stand_up,T).
-holds(sitting_on(S),T+1) :- action(stand_up,T), object(S), holds(sitting_on(S),T).
:- action(switch_off(X),T), not has_switch(X).
:- action(switch_off(X),T), not holds(close_to(X),T).
:- action(switch_off(X),T), not holds(switched_on(X),T).
:- action(switch_off(X),T), not object(X).
-holds(switched_on(X),T+1) :- action(switch_off(X),T).
:- action(switch_on(X),T), holds(switched_on(X),T).
:- action(switch_on(X),T), not has_switch(X).
:- action(switch_on(X),T), not holds(close_to(X),T).
:- action(switch_on(X),T), not object(X).
holds(switched_on(X),T+1) :- action(switch_on(X),T).
:- action(unlock(X),T), not can_open(X).
:- action(unlock(X),T), not holds(close_to(X),T).
:- action(unlock(X),T), not holds(locked(X),T).
:- action(unlock(X),T), not object(X).
-holds(locked(X),T+1) :- action(unlock(X),T).
:- action(walk(X),T), grabbable(X).
:- action(walk(X),T), holds(close_to(X),T).
:- action(walk(X),T), holds(sitting,T).
:- action(walk(X),T), not object(X).
holds(close_to(X),T+1) :- action(walk(X),T).
holds(close_to(Y),T+1) :- action(walk(X),T), object(Y), holds(inside(Y,X),T), not holds(closed(X),T).
holds(close_to(Y),T+1) :- action(walk(X),T), object(Y), holds(on(Y,X),T).
-holds(close_to(Y),T+1) :- action(walk(X),T), object(Y), holds(close_to(Y),T), not holds(holding(Y),T), not holds(on(Y,X),T), not holds(inside(Y,X),T).
:- action(wash(X,S),T), not holds(close_to(S),T).
:- action(wash(X,S),T), not holds(dirty(X),T).
:- action(wash(X,S),T), not holds(holding(X),T).
:- action(wash(X,S),T), not object(S).
:- action(wash(X,S),T), not object(X).
:- action(wash(X,S),T), not washer(S).
-holds(dirty(X),T+1) :- action(wash(X,S),T).
