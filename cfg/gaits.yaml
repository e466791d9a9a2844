# Gait library: each gait is a cyclic sequence of contact-indicator rows, one row per contact
# switch (one command duration each), one column per end-effector in the robot config's order
# (Go2: FL, FR, RL, RR). 1 = the end-effector must be in contact, 0 = it must be in the air.
# Add a gait by adding rows here; no code changes.
trot:
  - [1, 0, 0, 1]
  - [0, 1, 1, 0]
pace:
  - [1, 0, 1, 0]
  - [0, 1, 0, 1]
bound:
  - [1, 1, 0, 0]
  - [0, 0, 1, 1]
jump:        # all feet together: stance, then flight
  - [1, 1, 1, 1]
  - [0, 0, 0, 0]
crawl:       # one foot at a time: RL, FL, RR, FR
  - [1, 1, 0, 1]
  - [0, 1, 1, 1]
  - [1, 1, 1, 0]
  - [1, 0, 1, 1]
