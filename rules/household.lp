% ground truth of household (static setting, seed 0)

:- action(clean(O,R),T), not can_clean(R).
:- action(clean(O,R),T), not cleanable(O).
:- action(clean(O,R),T), not holds(holding(O),T).
:- action(clean(O,R),T), not holds(robot_at(R),T).
:- action(clean(O,R),T), not object(O).
:- action(clean(O,R),T), not receptacle(R).
holds(is_clean(O),T+1) :- action(clean(O,R),T).
:- action(close(R),T), holds(is_closed(R),T).
:- action(close(R),T), not holds(robot_at(R),T).
:- action(close(R),T), not openable(R).
:- action(close(R),T), not receptacle(R).
holds(is_closed(R),T+1) :- action(close(R),T).
:- action(cool(O,R),T), not can_cool(R).
:- action(cool(O,R),T), not coolable(O).
:- action(cool(O,R),T), not holds(holding(O),T).
:- action(cool(O,R),T), not holds(robot_at(R),T).
:- action(cool(O,R),T), not object(O).
:- action(cool(O,R),T), not receptacle(R).
holds(is_cool(O),T+1) :- action(cool(O,R),T).
-holds(is_hot(O),T+1) :- action(cool(O,R),T).
:- action(examine(O),T), not holds(holding(O),T).
:- action(examine(O),T), not object(O).
:- action(go_to(R),T), holds(robot_at(R),T).
:- action(go_to(R),T), not receptacle(R).
holds(robot_at(R),T+1) :- action(go_to(R),T).
-holds(robot_at(X),T+1) :- action(go_to(R),T), receptacle(X), holds(robot_at(X),T).
:- action(heat(O,R),T), not can_heat(R).
:- action(heat(O,R),T), not heatable(O).
:- action(heat(O,R),T), not holds(holding(O),T).
:- action(heat(O,R),T), not holds(robot_at(R),T).
:- action(heat(O,R),T), not object(O).
:- action(heat(O,R),T), not receptacle(R).
holds(is_hot(O),T+1) :- action(heat(O,R),T).
-holds(is_cool(O),T+1) :- action(heat(O,R),T).
:- action(inspect(R),T), not holds(robot_at(R),T).
:- action(inspect(R),T), not receptacle(R).
:- action(open(R),T), not holds(is_closed(R),T).
:- action(open(R),T), not holds(robot_at(R),T).
:- action(open(R),T), not openable(R).
:- action(open(R),T), not receptacle(R).
-holds(is_closed(R),T+1) :- action(open(R),T).
:- action(pick_up(O,R),T), holds(is_closed(R),T).
:- action(pick_up(O,R),T), not holds(at(O,R),T).
:- action(pick_up(O,R),T), not holds(hand_empty,T).
:- action(pick_up(O,R),T), not holds(robot_at(R),T).
:- action(pick_up(O,R),T), not object(O).
:- action(pick_up(O,R),T), not pickupable(O).
:- action(pick_up(O,R),T), not receptacle(R).
holds(holding(O),T+1) :- action(pick_up(O,R),T).
-holds(at(O,R),T+1) :- action(pick_up(O,R),T).
-holds(hand_empty,T+1) :- action(pick_up(O,R),T).
:- action(plug_in(R),T), holds(is_plugged_in(R),T).
:- action(plug_in(R),T), not holds(robot_at(R),T).
:- action(plug_in(R),T), not pluggable(R).
:- action(plug_in(R),T), not receptacle(R).
holds(is_plugged_in(R),T+1) :- action(plug_in(R),T).
:- action(put(O,R),T), holds(is_closed(R),T).
:- action(put(O,R),T), not holds(holding(O),T).
:- action(put(O,R),T), not holds(robot_at(R),T).
:- action(put(O,R),T), not object(O).
:- action(put(O,R),T), not receptacle(R).
holds(at(O,R),T+1) :- action(put(O,R),T).
holds(hand_empty,T+1) :- action(put(O,R),T).
-holds(holding(O),T+1) :- action(put(O,R),T).
:- action(slice(O,K,R),T), not holds(at(O,R),T).
:- action(slice(O,K,R),T), not holds(holding(K),T).
:- action(slice(O,K,R),T), not holds(robot_at(R),T).
:- action(slice(O,K,R),T), not object(K).
:- action(slice(O,K,R),T), not object(O).
:- action(slice(O,K,R),T), not receptacle(R).
:- action(slice(O,K,R),T), not sharp(K).
:- action(slice(O,K,R),T), not sliceable(O).
holds(is_sliced(O),T+1) :- action(slice(O,K,R),T).
:- action(toggle_off(L,R),T), not holds(at(L,R),T).
:- action(toggle_off(L,R),T), not holds(is_on(L),T).
:- action(toggle_off(L,R),T), not holds(robot_at(R),T).
:- action(toggle_off(L,R),T), not object(L).
:- action(toggle_off(L,R),T), not receptacle(R).
:- action(toggle_off(L,R),T), not toggleable(L).
-holds(is_on(L),T+1) :- action(toggle_off(L,R),T).
:- action(toggle_on(L,R),T), holds(is_on(L),T).
:- action(toggle_on(L,R),T), not holds(at(L,R),T).
:- action(toggle_on(L,R),T), not holds(robot_at(R),T).
:- action(toggle_on(L,R),T), not object(L).
:- action(toggle_on(L,R),T), not receptacle(R).
:- action(toggle_on(L,R),T), not toggleable(L).
holds(is_on(L),T+1) :- action(toggle_on(L,R),T).
:- action(unlock(R),T), not holds(is_locked(R),T).
:- action(unlock(R),T), not holds(robot_at(R),T).
:- action(unlock(R),T), not openable(R).
:- action(unlock(R),T), not receptacle(R).
-holds(is_locked(R),T+1) :- action(unlock(R),T).
