# crafting: grid generator, tasks of appendix Table 7, settings, and hidden precondition shifts.
domain: domain.pddl
templates: templates.yaml
generator: grid
exogenous: [ev_drift, ev_unequip]
agent_init: ["handsfree(steve)"]
max_steps: 40
# the paper's dynamics-predicate categories (tab:ana:cat), for per-category rule F1 (nesyc bench categories)
predicate_categories:
  attribute: [isgrass, islog, isplanks, agent, moveable, static]
  status: [inventory, equipped, handsfree, hypothetical]
  spatiality: [at, agentat]
grid: {rows: [3, 4], cols: [3, 4], type: static, agent_at: "agentat({l})"}
items:                   # kind: PDDL type, how many, fluents at start ({o} the item, {l} a random cell)
  grass: {type: moveable, count: [1, 3], init: ["isgrass({o})", "at({o},{l})"]}
  log:   {type: moveable, count: [1, 3], init: ["islog({o})", "at({o},{l})"]}
  new:   {type: moveable, count: [1, 2], init: ["hypothetical({o})"]}

observability:          # partial (env kwarg observability="partial"): what the agent sees
  located: ["at({o},{r})"]
  carried: ["inventory({o})", "equipped({o},steve)"]
  in_view: ["agentat({r})"]

settings:
  static: {}
  low: {event_probability: 0.15, events_touch_plan: true, shifts: [1, 1], shift_probability: 0.25}
  high: {event_probability: 0.15, events_touch_plan: true, goal_change_probability: 0.6, shift_probability: 1.0, shifts: [1, 3]}

tasks:
  move_and_equip:
    goal: ["agentat({l})", "equipped({o},steve)"]
    slots:
      o: {type: moveable, where: ["isgrass({o})"]}
      l: {type: static, not_holding: ["agentat({l})"]}
  collect_and_move:
    goal: ["inventory({o})", "agentat({l})"]
    slots:
      o: {type: moveable, where: ["isgrass({o})"]}
      l: {type: static, not_holding: ["agentat({l})"]}
  craft_and_equip:
    goal: ["isplanks({n})", "equipped({n},steve)"]
    slots:
      n: {type: moveable, where: ["hypothetical({n})"]}
  move_and_inventory:
    goal: ["agentat({l})", "inventory({o})"]
    slots:
      o: {type: moveable, where: ["islog({o})"]}
      l: {type: static, not_holding: ["agentat({l})"]}
  equip_and_inventory:
    goal: ["equipped({o},steve)", "inventory({o2})"]
    slots:
      o: {type: moveable, where: ["isgrass({o})"]}
      o2: {type: moveable, where: ["islog({o2})"]}
  craft_and_inventory:
    goal: ["isplanks({n})", "inventory({n})"]
    slots:
      n: {type: moveable, where: ["hypothetical({n})"]}

shifts:                  # high: 1-3 per episode, each accepted only where it breaks the plan the unshifted
                         # rules would follow from its step; setup changes fluents so that it can
  hands_free_to_pick:
    description: "picking an item up needs free hands: nothing may be equipped"
    preconditions: {pick: ["handsfree(?a)"]}
  hands_free_to_craft:
    description: "crafting planks needs free hands: nothing may be equipped"
    preconditions: {craftplank: ["handsfree(?a)"]}
  hands_free_to_move:
    description: "moving needs free hands: nothing may be equipped"
    preconditions: {move: ["handsfree(?a)"]}
  tool_to_craft:         # a tool held
    description: "crafting planks needs a tool in hand: something must be equipped"
    preconditions: {craftplank: ["not handsfree(?a)"]}
  picked_into_hand:      # a changed effect
    description: "a picked item goes straight into the hand as well"
    effects: {pick: ["equipped(?o,?a)", "not handsfree(?a)"]}
  craft_in_place:        # a removed precondition: the old rules are over-cautious
    description: "logs are too heavy to pick up, and planks are crafted from a log that is not carried"
    remove_preconditions: {craftplank: ["inventory(?log)"]}
    preconditions: {pick: ["not islog(?o)"]}
