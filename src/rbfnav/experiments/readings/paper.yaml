# The reading of the paper we argue is the most faithful: docs/algorithm.md, "The paper reading",
# gives the sentence of the paper behind each line. Committed before any run of the claims on it.
summary: the most faithful reading (argued in docs/algorithm.md)
choice: none (the reference the other readings change one choice of)
config:
  # Initial V: "a good solution is to cause that function maximum is in the target point", at a
  # scale where the paper's negative reinforcement of 0.0001 can make V near obstacles "smaller":
  # the obstacle-free world's values times 0.001, the target neuron held at r = 10.
  init: target
  init_scale: 0.001
  # ... and that maximum is at the target itself: the grid neurons inside the target disc start at
  # r, like the target neuron. Scaled by 0.001 like the others, they held V at the target below its
  # surroundings for good, since an episode ends in the disc and nothing there is ever updated
  # (docs/algorithm.md, "V's maximum at the target"; corrected after the claims had run on it, and
  # kept as the grid-dip reading).
  disc_init: reward
  # Width: equation (6) changes "the weight y_p of the RBF neuron ... instead of the exact V(x)
  # value", an approximation that holds where that neuron dominates V near its centre, i.e. a width
  # of half the spacing (the neuron's share of V at its centre is 0.62 here, 0.16 at sigma = spacing).
  grid_spacing: 0.5
  sigma: 0.25
  # The greedy search tests V "in a radius defining possible robot positions": every point of the
  # circle (Fig. 2); the sensors only look "on its movement way".
  candidate_filter: "off"
  # Equation (6) backs x_{t-1} up from x_t with one gamma: the reflex is part of the interval
  # between two learning steps ("in each learning step t ..., if there is no obstacle").
  discount: interval
  # Section 4.2: "stopping the learning in a moment of approaching an obstacle and starting
  # moving around it ...; after finishing bypassing phase, the robot went back to the described
  # earlier learning mode". Learning stops: no update of equation (6) spans the bypass, which
  # would back the state before it up from V up to 8 m further on (docs/algorithm.md, "Learning
  # across a bypass"; the one-gamma bridge is the bypass-bridge reading).
  bypass_learning: stop
  # "the RBF neuron which is closest to real state x_{t-1}": the target neuron is a neuron of the
  # network, so it is updated when as close as a grid neuron (the target on a grid node).
  nearest_tie: target
  # Bypass duration, which the paper leaves to the supervisor: 200 steps (4 m) when fixed, 50 to
  # 400 steps (1 to 8 m) when random.
  bypass_steps: 200
  bypass_min_steps: 50
  bypass_max_steps: 400
