# The tabletop's objects as data. Lengths in metres, masses in kilograms, forces in newtons.
# The simulator uses these physical parameters; outcomes of grasps are not listed anywhere: PyBullet decides.

# Paper Table 9: the grab region is an offset from the object's centre point, as a share of its diameter
# (the grasp point is placed at the middle of the range, across the fingers). `opening` is the finger gap
# the hand opens to before it closes: the precision pinch opens only 5 cm. The force grows with the
# region, as a wider grasp closes with more of the hand. `classes` are the grip's static facts the agent
# can see.
grips:
  precision: {region: [0.0, 0.1], opening: 0.05, force: 5, classes: [gentle_grip]}
  focus:     {region: [0.1, 0.2], opening: 0.078, force: 10, classes: []}
  standard:  {region: [0.2, 0.3], opening: 0.08, force: 20, classes: [firm_grip]}
  balance:   {region: [0.3, 0.4], opening: 0.08, force: 40, classes: [firm_grip, strong_grip]}
  power:     {region: [0.4, 0.5], opening: 0.08, force: 80, classes: [firm_grip, strong_grip, max_grip]}

# Size classes by the width the jaws must span (the gripper opens 8 cm), weight classes by mass,
# "thin" by height. These are what the agent sees; break forces and friction stay hidden.
classes:
  size: {small: 0.05, medium: 0.078}        # below 5 cm small, below 7.8 cm medium, else large
  weight: {light: 0.5, heavy: 3.5}          # below 0.5 kg light, below 3.5 kg heavy, else very_heavy
  thin: 0.02

# Movable kinds. `grip` is the expert's grip, used only by the reference planner.
kinds:
  cube:  {shape: box, size: [0.04, 0.04, 0.04], mass: 0.1, friction: 0.8, grip: standard}
  block: {shape: box, size: [0.06, 0.06, 0.05], mass: 2.0, friction: 0.6, grip: balance}
  box:   {shape: box, size: [0.12, 0.12, 0.08], mass: 0.3, friction: 0.6}
  cup:   {shape: cylinder, radius: 0.032, height: 0.09, mass: 0.03, friction: 0.5, break_force: 30,
          fragile: true, grip: focus}
  tile:  {shape: box, size: [0.05, 0.05, 0.025], mass: 0.1, friction: 0.8, grip: standard, hole: 0.012}
  disc:  {shape: cylinder, radius: 0.03, height: 0.016, mass: 0.03, friction: 0.6, spring_force: 20,
          grip: focus, hole: 0.012}

# Fixed furniture. Receptacles are built from boxes: a floor and walls of the given height. A peg is a
# plate with a rod that collides; Hanoi pieces (tiles, discs) have a hole and slide down it.
fixtures:
  tray: {size: [0.2, 0.2], wall: 0.02, receptacle: true}
  bin:  {size: [0.16, 0.16], wall: 0.07, receptacle: true}
  peg:  {radius: 0.045, height: 0.01, rod: 0.006, rod_height: 0.045}

instances:
  red_cube_1:      {kind: cube, color: [0.85, 0.15, 0.15]}
  blue_cube_1:     {kind: cube, color: [0.15, 0.3, 0.85]}
  green_cube_1:    {kind: cube, color: [0.2, 0.7, 0.25]}
  yellow_cube_1:   {kind: cube, color: [0.9, 0.8, 0.15]}
  wood_block_1:    {kind: block, color: [0.6, 0.4, 0.2]}
  iron_block_1:    {kind: block, mass: 5.0, friction: 0.5, grip: power, color: [0.45, 0.45, 0.5]}
  cardboard_box_1: {kind: box, color: [0.75, 0.6, 0.4]}
  paper_cup_1:     {kind: cup, color: [0.95, 0.95, 0.9]}
  paper_cup_2:     {kind: cup, color: [0.9, 0.85, 0.95]}
  paper_cup_3:     {kind: cup, color: [0.85, 0.95, 0.9]}
  tile_1:          {kind: tile, size: [0.04, 0.04, 0.025], color: [0.9, 0.5, 0.1]}
  tile_2:          {kind: tile, size: [0.055, 0.055, 0.025], color: [0.2, 0.6, 0.8]}
  tile_3:          {kind: tile, size: [0.07, 0.07, 0.025], color: [0.5, 0.2, 0.6]}
  disc_1:          {kind: disc, radius: 0.02, color: [0.95, 0.3, 0.3]}
  disc_2:          {kind: disc, radius: 0.028, color: [0.3, 0.8, 0.3]}
  disc_3:          {kind: disc, radius: 0.036, color: [0.3, 0.3, 0.95]}
  goal_tray:       {kind: tray, color: [0.3, 0.3, 0.35]}
  trash_bin:       {kind: bin, color: [0.25, 0.45, 0.3]}
  peg_1:           {kind: peg, color: [0.35, 0.25, 0.2]}
  peg_2:           {kind: peg, color: [0.35, 0.25, 0.2]}
  peg_3:           {kind: peg, color: [0.35, 0.25, 0.2]}

# Fixture positions (x, y on the table, robot base at the origin) and the free area for objects.
layout:
  goal_tray: [0.42, -0.36]
  trash_bin: [0.42, 0.36]
  peg_1: [0.62, -0.15]
  peg_2: [0.62, 0.0]
  peg_3: [0.62, 0.15]
  jitter: 0.02
  area: {x: [0.37, 0.64], y: [-0.2, 0.2]}

# Scenes per task. `high` objects replace or join the originals in the high setting.
tasks:
  pick_place:
    objects: [red_cube_1, blue_cube_1, wood_block_1, paper_cup_1, cardboard_box_1]
    fixtures: [goal_tray, trash_bin]
    high_objects: [iron_block_1]
    targets: [red_cube_1, blue_cube_1, wood_block_1, paper_cup_1]
    high_targets: [iron_block_1, wood_block_1, red_cube_1]
  clean_up:
    objects: [paper_cup_1, paper_cup_2, red_cube_1, cardboard_box_1]
    fixtures: [goal_tray, trash_bin]
    high_objects: [paper_cup_3, iron_block_1]
  stack:
    objects: [red_cube_1, blue_cube_1, green_cube_1, wood_block_1]
    fixtures: [goal_tray, trash_bin]
    high_objects: [yellow_cube_1]
  hanoi:
    tower: [tile_1, tile_2, tile_3]
    high_tower: [disc_1, disc_2, disc_3]
    fixtures: [peg_1, peg_2, peg_3, goal_tray]
    objects: [red_cube_1, wood_block_1]
