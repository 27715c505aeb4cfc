% ground truth of crafting (static setting, seed 0)

:- action(craftplank(A,O,LOG),T), not agent(A).
:- action(craftplank(A,O,LOG),T), not holds(hypothetical(O),T).
:- action(craftplank(A,O,LOG),T), not holds(inventory(LOG),T).
:- action(craftplank(A,O,LOG),T), not holds(islog(LOG),T).
:- action(craftplank(A,O,LOG),T), not moveable(LOG).
:- action(craftplank(A,O,LOG),T), not moveable(O).
holds(inventory(O),T+1) :- action(craftplank(A,O,LOG),T).
holds(isplanks(O),T+1) :- action(craftplank(A,O,LOG),T).
-holds(hypothetical(O),T+1) :- action(craftplank(A,O,LOG),T).
-holds(inventory(LOG),T+1) :- action(craftplank(A,O,LOG),T), LOG != O.
-holds(islog(LOG),T+1) :- action(craftplank(A,O,LOG),T).
:- action(equip(A,O),T), not agent(A).
:- action(equip(A,O),T), not holds(handsfree(A),T).
:- action(equip(A,O),T), not holds(inventory(O),T).
:- action(equip(A,O),T), not moveable(O).
holds(equipped(O,A),T+1) :- action(equip(A,O),T).
-holds(handsfree(A),T+1) :- action(equip(A,O),T).
-holds(inventory(O),T+1) :- action(equip(A,O),T).
:- action(move(A,FROM,TO),T), FROM = TO.
:- action(move(A,FROM,TO),T), not agent(A).
:- action(move(A,FROM,TO),T), not holds(agentat(FROM),T).
:- action(move(A,FROM,TO),T), not static(FROM).
:- action(move(A,FROM,TO),T), not static(TO).
holds(agentat(TO),T+1) :- action(move(A,FROM,TO),T).
-holds(agentat(FROM),T+1) :- action(move(A,FROM,TO),T).
:- action(pick(A,O,L),T), not agent(A).
:- action(pick(A,O,L),T), not holds(agentat(L),T).
:- action(pick(A,O,L),T), not holds(at(O,L),T).
:- action(pick(A,O,L),T), not moveable(O).
:- action(pick(A,O,L),T), not static(L).
holds(inventory(O),T+1) :- action(pick(A,O,L),T).
-holds(at(O,L),T+1) :- action(pick(A,O,L),T).
:- action(recall(A,O),T), not agent(A).
:- action(recall(A,O),T), not holds(equipped(O,A),T).
:- action(recall(A,O),T), not moveable(O).
holds(handsfree(A),T+1) :- action(recall(A,O),T).
holds(inventory(O),T+1) :- action(recall(A,O),T).
-holds(equipped(O,A),T+1) :- action(recall(A,O),T).
