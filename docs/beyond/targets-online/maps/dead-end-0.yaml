name: dead-end-0
size:
- 10.0
- 10.0
target:
- 4.736
- 8.5
target_radius: 0.3
obstacles:
- type: rectangle
  min:
  - 1.5
  - 6.0
  max:
  - 10.0
  - 6.15
- type: rectangle
  min:
  - 4.086
  - 2.5
  max:
  - 4.236
  - 6.0
- type: rectangle
  min:
  - 5.236
  - 2.5
  max:
  - 5.386
  - 6.0
