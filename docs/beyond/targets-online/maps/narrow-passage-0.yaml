name: narrow-passage-0
size:
- 10.0
- 10.0
target:
- 4.469
- 8.5
target_radius: 0.3
obstacles:
- type: rectangle
  min:
  - 0.0
  - 4.5
  max:
  - 5.073
  - 5.5
- type: rectangle
  min:
  - 5.55
  - 4.5
  max:
  - 10.0
  - 5.5
