# crafting: instruction phrasings beyond templates.yaml (nesyc_cli/paraphrases.py). static keeps the
# templates; low and high draw from held_out, which the goal parser reads by slot filling, not by pattern.
names:                   # other names for a kind (the words a constant's name starts with)
  loc: [location, cell, square, tile, spot, position, place]
  grass: [grass patch, patch of grass, tuft of grass]
  log: [wood log, tree log, piece of wood]
  new: [new item, new material, uncrafted item]
cues:                    # words that say a goal predicate should hold
  agentat: [go, move, walk, head, travel, end up, finish, arrive, stand, reach, wind up, make way, step,
            stop, go over, be at, get to]
  equipped: [equip, hold ready, wield, in hand, hold, ready, armed, brandish, holding]
  inventory: [inventory, collect, gather, pick up, keep, stash, store, carry, obtain, acquire, pocket,
              bag, backpack, grab, take]
  isplanks: [plank, craft, board, lumber, make plank, turn into plank]
tasks:
  move_and_equip:
    train:
      - "Go to {l} and equip {o}."
      - "Equip {o}, then move to {l}."
      - "Walk to {l} with {o} equipped."
      - "Head to {l} and hold {o} ready."
    held_out:
      - "Could you wield {o} and make your way to {l}?"
      - "Please equip {o} and then travel to {l}."
      - "Stand at {l} holding {o} ready."
      - "I want you at {l} with {o} in hand."
      - "Get to {l} and equip {o} there."
      - "Equip {o} before you walk over to {l}, please."
      - "Finish at {l}, wielding {o}."
  collect_and_move:
    train:
      - "Gather {o} and go to {l}."
      - "Pick up {o}, then walk to {l}."
      - "Collect {o} and head over to {l}."
      - "Put {o} in the inventory and move to {l}."
    held_out:
      - "Could you collect {o} and then make your way to {l}?"
      - "Please pick up {o} and travel to {l}."
      - "Stash {o} in your bag and end up at {l}."
      - "I want {o} in your inventory and you at {l}."
      - "Go grab {o}, then walk over to {l}."
      - "Obtain {o} before heading to {l}, please."
      - "Finish at {l} carrying {o}."
  craft_and_equip:
    train:
      - "Craft planks out of {n} and equip them."
      - "Make planks from {n}, then hold them ready."
      - "Turn {n} into planks and wield them."
      - "Equip the planks you craft from {n}."
    held_out:
      - "Could you craft planks from {n} and then equip them?"
      - "Please make planks out of {n} and hold them ready."
      - "I want the planks made from {n} equipped."
      - "Turn {n} into planks, then wield them, please."
      - "Craft {n} into planks and have them in hand."
      - "Make planks of {n} and get them equipped."
      - "Use {n} to craft planks and hold them ready to use."
  move_and_inventory:
    train:
      - "Go to {l} with {o} in your inventory."
      - "Collect {o}, then walk to {l}."
      - "Pick up {o} and head to {l}."
      - "Keep {o} in your inventory and move to {l}."
    held_out:
      - "Could you gather {o} and make your way to {l}?"
      - "Please put {o} in your inventory and travel to {l}."
      - "Stash {o} in your bag and end up at {l}."
      - "I want {o} in your inventory and you standing at {l}."
      - "Go grab {o}, then walk over to {l}."
      - "Obtain {o} before heading to {l}, please."
      - "Finish at {l} carrying {o}."
  equip_and_inventory:
    train:
      - "Equip {o} and collect {o2}."
      - "Hold {o} ready and keep {o2} in the inventory."
      - "Pick up {o2} while you wield {o}."
      - "Gather {o2} and equip {o}."
    held_out:
      - "Could you equip {o} and also pick up {o2}?"
      - "Please wield {o} and stash {o2} in your inventory."
      - "I want {o} in hand and {o2} in your bag."
      - "Collect {o2}, then hold {o} ready, please."
      - "Have {o} equipped and {o2} stored in the inventory."
      - "Grab {o2} and keep {o} ready to use."
      - "Get {o2} into your backpack while holding {o} ready."
  craft_and_inventory:
    train:
      - "Craft planks out of {n} and keep them."
      - "Make planks from {n}, then put them in the inventory."
      - "Turn {n} into planks and store them."
      - "Collect the planks you craft from {n}."
    held_out:
      - "Could you craft planks from {n} and then store them?"
      - "Please make planks out of {n} and keep them in your inventory."
      - "I want the planks made from {n} in your bag."
      - "Turn {n} into planks, then stash them, please."
      - "Craft {n} into planks and carry them with you."
      - "Make planks of {n} and put them in your backpack."
      - "Use {n} to craft planks and keep them in the inventory."
