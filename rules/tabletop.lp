% Expert rules of the PyBullet tabletop for the original objects (cubes, blocks, boxes, cups, tiles).
% They state what the simulation does; the physics behind each is noted. Grip classes are statics:
% firm_grip(standard;balance;power), strong_grip(balance;power), gentle_grip(precision), max_grip(power).
% The grips are the paper's Table 9 grab regions: each closes the hand at its share of the diameter off
% the centre (precision 5 %, power 45 %), opened as wide as that needs (precision 5 cm, focus 7.8 cm, the
% others 8 cm), with its force (5, 10, 20, 40, 80 N).
% Not covered on purpose (the high setting's new objects): thin discs spring out of every firm grip
% (unharmed: the next grip can be tried), and very heavy blocks slip out of every grip but power.

% ---- grasp(O,G)
% Only movable objects, and only with the gripper open and empty.
:- action(grasp(O,G),T), not object(O).
% Whatever lies on top is in the way of the fingers.
:- action(grasp(O,G),T), not holds(clear(O),T).
:- action(grasp(O,G),T), not grip(G).
:- action(grasp(O,G),T), not holds(gripper_open,T).
% Wider than the 8 cm opening: the fingers land on top and close on nothing.
:- action(grasp(O,G),T), large(O).
% The precision pinch opens 5 cm: the fingertips land on anything wider.
:- action(grasp(O,G),T), medium(O), gentle_grip(G).
% The power grip closes at the rim, where a round side slopes away from the pads: it is pushed out.
:- action(grasp(O,G),T), round(O), max_grip(G).
% Too heavy for the grip force: the object slips when lifted.
:- action(grasp(O,G),T), heavy(O), not strong_grip(G).
% Fragile objects give way under strong grips.
:- action(grasp(O,G),T), fragile(O), strong_grip(G).
% A crushed object has no strength left: it gives way under any grip.
:- action(grasp(O,G),T), holds(broken(O),T).
holds(holding(O),T+1) :- action(grasp(O,G),T).
-holds(gripper_open,T+1) :- action(grasp(O,G),T).
-holds(on(O,S),T+1) :- action(grasp(O,G),T), holds(on(O,S),T).
-holds(in(O,R),T+1) :- action(grasp(O,G),T), holds(in(O,R),T).
holds(clear(S),T+1) :- action(grasp(O,G),T), holds(on(O,S),T), holds(clear(O),T), S != table.
-holds(at_home,T+1) :- action(grasp(O,G),T).
-holds(gripper_above(X),T+1) :- action(grasp(O,G),T), holds(gripper_above(X),T).

% ---- place(O,X): set the held object down on the table, a receptacle, an object or a peg.
:- action(place(O,X),T), not holds(holding(O),T).
% Nothing goes onto itself: the env answers "Nothing happens.".
:- action(place(O,O),T).
:- action(place(O,X),T), not receptacle(X), X != table, not holds(clear(X),T).
% The rules of the Tower of Hanoi (stated in its instruction): a piece goes onto a peg or a larger piece.
:- action(place(O,X),T), smaller(X,O).
:- action(place(O,X),T), piece(O), not peg(X), not piece(X).
holds(on(O,X),T+1) :- action(place(O,X),T), not receptacle(X).
holds(in(O,X),T+1) :- action(place(O,X),T), receptacle(X).
-holds(holding(O),T+1) :- action(place(O,X),T).
holds(gripper_open,T+1) :- action(place(O,X),T).
-holds(clear(X),T+1) :- action(place(O,X),T), not receptacle(X), X != table.
-holds(at_home,T+1) :- action(place(O,X),T).
-holds(gripper_above(Y),T+1) :- action(place(O,X),T), holds(gripper_above(Y),T).

% ---- move_to(X): the gripper hovers above X.
:- action(move_to(X),T), holds(holding(X),T).
holds(gripper_above(X),T+1) :- action(move_to(X),T).
-holds(gripper_above(Y),T+1) :- action(move_to(X),T), holds(gripper_above(Y),T), Y != X.
-holds(at_home,T+1) :- action(move_to(X),T).

% ---- open_gripper: whatever is held drops into or onto what lies below; the game forbids dropping a piece.
:- action(open_gripper,T), holds(holding(O),T), piece(O).
holds(gripper_open,T+1) :- action(open_gripper,T).
-holds(holding(O),T+1) :- action(open_gripper,T), holds(holding(O),T).
holds(in(O,R),T+1) :- action(open_gripper,T), holds(holding(O),T), holds(gripper_above(R),T), receptacle(R).

% ---- back_to_default_pose
holds(at_home,T+1) :- action(back_to_default_pose,T).
-holds(gripper_turned,T+1) :- action(back_to_default_pose,T).
-holds(gripper_above(X),T+1) :- action(back_to_default_pose,T), holds(gripper_above(X),T).

% ---- rotate(D,N): a quarter turn either way turns the gripper, or straightens it again.
holds(gripper_turned,T+1) :- action(rotate(D,90),T), not holds(gripper_turned,T).
-holds(gripper_turned,T+1) :- action(rotate(D,90),T), holds(gripper_turned,T).
-holds(at_home,T+1) :- action(rotate(D,N),T).
