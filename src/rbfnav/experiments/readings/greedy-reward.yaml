# Section 2 defines the greedy policy as one that "chooses its action to maximize an immediate
# reward and a discounted next state value"; section 3's step 1 tests only V on the circle. Here a
# candidate point scores gamma V, plus r when the move to it enters the target disc: the greedy
# choice of section 2. Argued in docs/algorithm.md and committed before any run of the claims.
summary: the greedy choice of section 2 (reward plus discounted V), not V alone
choice: the greedy search's score
extends: paper
config:
  greedy_score: reward
