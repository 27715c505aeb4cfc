# virtualhome: instruction phrasings beyond templates.yaml (nesyc_cli/paraphrases.py). static keeps the
# templates; low and high draw from held_out, which the goal parser reads by slot filling, not by pattern.
names:                   # other names for a kind (the words a constant's name starts with)
  kitchen_table: [dining table, dinner table]
  kitchen_counter: [counter, countertop, worktop]
  coffee_table: [low table]
  desk: [writing desk, work desk]
  bookshelf: [bookcase, book shelf, shelf]
  sofa: [couch, settee]
  chair: [seat, stool]
  fridge: [refrigerator, icebox]
  microwave: [microwave oven]
  dishwasher: [dish washer]
  washing_machine: [washer, laundry machine]
  kitchen_cabinet: [kitchen cupboard, cupboard]
  cabinet: [cupboard]
  closet: [wardrobe]
  sink: [basin]
  stove: [cooker, hob, oven]
  coffee_maker: [coffee machine]
  tv: [television, telly]
  computer: [pc, desktop computer]
  radio: [stereo]
  table_lamp: [lamp, desk lamp]
  light: [lights, ceiling light, overhead light]
  painting: [picture]
  window: [windowpane]
  bread_slice: [slice of bread, piece of bread, toast]
  cereal: [cereal box, box of cereal]
  milk: [milk carton, carton of milk]
  juice: [juice box, bottle of juice]
  water_glass: [glass of water, glass, drinking glass]
  wine_glass: [wineglass, goblet]
  mug: [coffee mug, coffee cup, cup]
  plate: [dish]
  magazine: [journal]
  newspaper: [paper]
  remote_control: [remote, tv remote, clicker]
  cellphone: [phone, cell phone, mobile phone, mobile, smartphone]
  pillow: [cushion]
  towel: [bath towel, hand towel]
  keyboard: [computer keyboard]
  clothes_shirt: [shirt, t shirt, top]
cues:                    # words that say a goal predicate should hold
  "on": [put, place, set, leave, lay, move, bring, carry, drop, deposit, position, return, transfer, relocate,
       deliver, convey, onto, upon, on top, rest it]
  inside: [put, place, store, stow, leave, move, bring, carry, drop, deposit, stash, tuck, return, transfer,
           relocate, deliver, convey, into, inside, within]
  holding: [grab, fetch, get, hold, take, pick up, carry, bring along, snatch, hang on to, keep]
  sitting_on: [sit, seat, take seat, relax, rest, lie down, lounge, settle, perch, plop, sit down, chill out]
  switched_on: [turn on, switch on, power on, power up, start, activate, boot up, put on, fire up]
tasks:
  pick_and_place_on:
    train:
      - "Set the {o} on the {s}."
      - "Leave the {o} on top of the {s}."
      - "Take the {o} over to the {s} and put it down."
      - "Move the {o} onto the {s}."
    held_out:
      - "Could you bring the {o} over and lay it on the {s}?"
      - "Please put the {o} down on top of the {s}."
      - "The {o} belongs on the {s}; place it there."
      - "I'd like the {o} resting on the {s}."
      - "Go find the {o} and drop it onto the {s}."
      - "Carry the {o} to the {s} and set it down, please."
      - "Relocate the {o} so it sits upon the {s}."
  pick_and_place_in:
    train:
      - "Store the {o} in the {c}."
      - "Put the {o} away inside the {c}."
      - "Stow the {o} in the {c}."
      - "Move the {o} into the {c}."
    held_out:
      - "Could you tuck the {o} away in the {c}?"
      - "Please place the {o} inside the {c}."
      - "The {o} belongs in the {c}; put it there."
      - "I'd like the {o} stored away in the {c}."
      - "Go find the {o} and drop it into the {c}."
      - "Carry the {o} over to the {c} and leave it inside, please."
      - "Stash the {o} in the {c}."
  pick_and_sit:
    train:
      - "Take the {o} and sit down on the {s}."
      - "Hold the {o} while you sit on the {s}."
      - "Pick up the {o}, then have a seat on the {s}."
      - "Grab the {o} and rest on the {s}."
    held_out:
      - "Could you fetch the {o} and then sit on the {s}?"
      - "Please get the {o} and take a seat on the {s}."
      - "Pick the {o} up and settle down on the {s}."
      - "I'd like you seated on the {s} with the {o} in your hand."
      - "Go grab the {o}, then lounge on the {s}."
      - "Hold on to the {o} and relax on the {s}, please."
      - "Snatch the {o} and plop yourself down on the {s}."
  switch_on:
    train:
      - "Turn the {x} on."
      - "Power on the {x}."
      - "Switch the {x} on."
      - "Start the {x}."
    held_out:
      - "Could you switch on the {x}, please?"
      - "Please turn on the {x}."
      - "I'd like the {x} powered up."
      - "Go over to the {x} and turn it on."
      - "Make sure the {x} is switched on."
      - "Fire up the {x}."
      - "Activate the {x}, please."
