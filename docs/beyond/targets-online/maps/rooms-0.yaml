name: rooms-0
size:
- 12.0
- 9.0
target:
- 10.5
- 1.5
target_radius: 0.3
obstacles:
- type: rectangle
  min:
  - 0.0
  - 5.0
  max:
  - 1.344
  - 5.15
- type: rectangle
  min:
  - 2.7
  - 5.0
  max:
  - 6.204
  - 5.15
- type: rectangle
  min:
  - 7.525
  - 5.0
  max:
  - 9.029
  - 5.15
- type: rectangle
  min:
  - 10.053
  - 5.0
  max:
  - 12.0
  - 5.15
- type: rectangle
  min:
  - 4.0
  - 5.0
  max:
  - 4.15
  - 9.0
- type: rectangle
  min:
  - 8.0
  - 5.0
  max:
  - 8.15
  - 9.0
- type: rectangle
  min:
  - 3.0
  - 1.5
  max:
  - 6.0
  - 2.5
