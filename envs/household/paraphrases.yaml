# household: instruction phrasings beyond templates.yaml (nesyc_cli/paraphrases.py). static keeps the
# templates; low and high draw from held_out, which the goal parser reads by slot filling, not by pattern.
names:                   # other names for a kind (the words a constant's name starts with)
  countertop: [counter, kitchen counter, worktop]
  cabinet: [cupboard]
  fridge: [refrigerator, icebox]
  microwave: [microwave oven]
  sink_basin: [sink, basin]
  stove_burner: [stove, burner, hob]
  coffee_machine: [coffee maker]
  garbage_can: [trash can, garbage bin, trash bin, bin, wastebasket]
  shelf: [shelving, bookshelf]
  dining_table: [dinner table, kitchen table]
  side_table: [end table, nightstand, night table]
  coffee_table: [low table]
  sofa: [couch, settee]
  armchair: [easy chair]
  dresser: [chest of drawers]
  tv_stand: [tv table, television stand]
  bathtub_basin: [bathtub, tub, bath]
  laundry_hamper: [hamper, laundry basket]
  box: [carton, crate]
  mug: [coffee mug, coffee cup]
  cup: [teacup]
  plate: [dish, dinner plate]
  pan: [frying pan, skillet]
  pot: [saucepan, cooking pot]
  butter_knife: [table knife]
  dish_sponge: [sponge]
  cloth: [rag, dishcloth]
  soap_bar: [soap, bar of soap]
  wine_bottle: [bottle of wine]
  spray_bottle: [sprayer, spray]
  cd: [compact disc, disc]
  key_chain: [keys, keychain, key ring, bunch of keys]
  credit_card: [card, bank card]
  cellphone: [phone, cell phone, mobile phone, mobile, smartphone]
  remote_control: [remote, tv remote, clicker]
  alarm_clock: [alarm, clock]
  pillow: [cushion]
  watch: [wristwatch]
  tissue_box: [box of tissues, tissues, tissue]
  towel: [bath towel, hand towel]
  desk_lamp: [lamp, desk light, reading lamp]
  floor_lamp: [lamp, standing lamp, floor light]
  potato: [spud]
cues:                    # words that say a goal predicate should hold
  at: [put, place, set, leave, lay, move, bring, carry, take, drop, deposit, store, stow, return, stash,
       tuck, position, transfer, relocate, deliver, get, into, onto, inside]
  is_hot: [hot, heat, warm, warm up, heat up, toast, cook, microwave, reheat, hotter, piping]
  is_cool: [cold, cool, cool down, chill, chilly, refrigerate, cold one, colder, ice, frosty]
  is_clean: [clean, wash, rinse, scrub, wipe, cleanse, spotless, wash up, rinse off, tidy, launder, soap]
  holding: [hold, examine, inspect, look at, study, check, view, observe, scrutinize, read, keep in hand,
            grasp, pick up, grab]
  is_on: [turn on, switch on, light up, lit, illuminate, power on, in the light, under the light]
tasks:
  pick_and_place:
    train:
      - "Put the {o} in the {r}."
      - "Take the {o} to the {r}."
      - "Leave the {o} on the {r}."
      - "Set the {o} down on the {r}."
    held_out:
      - "Could you bring the {o} over to the {r}, please?"
      - "The {o} belongs on the {r}; please put it there."
      - "Go get the {o} and drop it off at the {r}."
      - "I'd like the {o} moved onto the {r}."
      - "Please store the {o} in the {r}."
      - "Carry the {o} to the {r} and leave it there."
      - "Relocate the {o} to the {r}."
  pick_two_and_place:
    train:
      - "Put both the {o} and the {o2} in the {r}."
      - "Take the {o} and the {o2} to the {r}."
      - "Leave the {o} and the {o2} on the {r}."
      - "Move the {o} and the {o2} onto the {r}."
    held_out:
      - "Could you gather the {o} and the {o2} and put them on the {r}?"
      - "Both the {o} and the {o2} should end up in the {r}."
      - "Please bring the {o}, then the {o2}, over to the {r}."
      - "Place the {o} on the {r}, and the {o2} too."
      - "I need the {o} and also the {o2} stored in the {r}."
      - "Carry the {o} as well as the {o2} to the {r}."
      - "Drop the {o} and the {o2} off at the {r}, please."
  clean_and_place:
    train:
      - "Wash the {o}, then put it in the {r}."
      - "Clean the {o} and leave it on the {r}."
      - "Put a washed {o} on the {r}."
      - "Scrub the {o} and set it on the {r}."
    held_out:
      - "Could you give the {o} a good rinse and then place it on the {r}?"
      - "Please put a spotless {o} in the {r}."
      - "Make sure the {o} is clean, then move it to the {r}."
      - "The {r} needs a clean {o}; wash one and bring it there."
      - "Wipe the {o} clean before leaving it on the {r}."
      - "I'd like the freshly washed {o} on the {r}."
      - "Rinse the {o} under water and store it in the {r}, please."
  heat_and_place:
    train:
      - "Heat the {o} and put it on the {r}."
      - "Warm the {o}, then leave it in the {r}."
      - "Put a warm {o} on the {r}."
      - "Heat up the {o} and set it on the {r}."
    held_out:
      - "Could you warm up the {o} and then leave it on the {r}?"
      - "Please place the heated {o} in the {r}."
      - "Make the {o} hot and bring it to the {r}."
      - "I want a hot {o} waiting on the {r}."
      - "Microwave the {o}, then move it onto the {r}."
      - "Toast the {o} a little and put it on the {r}, please."
      - "The {o} should be warmed before you place it in the {r}."
  cool_and_place:
    train:
      - "Cool the {o} and put it on the {r}."
      - "Chill the {o}, then leave it in the {r}."
      - "Put a cold {o} on the {r}."
      - "Cool down the {o} and set it on the {r}."
    held_out:
      - "Could you chill the {o} and then leave it on the {r}?"
      - "Please place the refrigerated {o} in the {r}."
      - "Make the {o} cold and bring it to the {r}."
      - "I want a nicely chilled {o} waiting on the {r}."
      - "Refrigerate the {o}, then move it onto the {r}."
      - "Let the {o} get cold first and put it on the {r}, please."
      - "The {o} should be cooled before you place it in the {r}."
  examine_in_light:
    train:
      - "Hold the {o} and switch on the {l}."
      - "Examine the {o} by the light of the {l}."
      - "Turn on the {l} and look at the {o}."
      - "Study the {o} under the {l}."
    held_out:
      - "Could you switch the {l} on and take a close look at the {o}?"
      - "Please inspect the {o} with the {l} turned on."
      - "Pick up the {o} and check it under the {l}."
      - "I'd like you to hold the {o} while the {l} is lit."
      - "Light up the {l} so you can examine the {o}."
      - "Grab the {o} and power on the {l} to view it."
      - "Observe the {o} closely in the light of the {l}."
