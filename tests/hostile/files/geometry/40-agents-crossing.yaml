# hostile: 40 small robots crossing (hard; must end within its time limit)
workspace:
  name: hostile-bay
  bounds: {min: [0, 0, 0], max: [6, 4, 1]}
  obstacles:
    - {shape: box, size: [1, 1, 1], pose: {xyz: [3, 2, 0.5]}}
robot_models:
  dot:
    kind: holonomic_2d
    geometry: [{shape: box, size: [0.1, 0.1, 0.1], pose: {xyz: [0, 0, 0.05]}}]
    max_velocity: [1.0, 1.0]
agents:
  - {id: r0, model: dot, start: [0.30, 0.5], goal: [5.76, 3.5]}
  - {id: r1, model: dot, start: [0.44, 0.5], goal: [5.62, 3.5]}
  - {id: r2, model: dot, start: [0.58, 0.5], goal: [5.48, 3.5]}
  - {id: r3, model: dot, start: [0.72, 0.5], goal: [5.34, 3.5]}
  - {id: r4, model: dot, start: [0.86, 0.5], goal: [5.20, 3.5]}
  - {id: r5, model: dot, start: [1.00, 0.5], goal: [5.06, 3.5]}
  - {id: r6, model: dot, start: [1.14, 0.5], goal: [4.92, 3.5]}
  - {id: r7, model: dot, start: [1.28, 0.5], goal: [4.78, 3.5]}
  - {id: r8, model: dot, start: [1.42, 0.5], goal: [4.64, 3.5]}
  - {id: r9, model: dot, start: [1.56, 0.5], goal: [4.50, 3.5]}
  - {id: r10, model: dot, start: [1.70, 0.5], goal: [4.36, 3.5]}
  - {id: r11, model: dot, start: [1.84, 0.5], goal: [4.22, 3.5]}
  - {id: r12, model: dot, start: [1.98, 0.5], goal: [4.08, 3.5]}
  - {id: r13, model: dot, start: [2.12, 0.5], goal: [3.94, 3.5]}
  - {id: r14, model: dot, start: [2.26, 0.5], goal: [3.80, 3.5]}
  - {id: r15, model: dot, start: [2.40, 0.5], goal: [3.66, 3.5]}
  - {id: r16, model: dot, start: [2.54, 0.5], goal: [3.52, 3.5]}
  - {id: r17, model: dot, start: [2.68, 0.5], goal: [3.38, 3.5]}
  - {id: r18, model: dot, start: [2.82, 0.5], goal: [3.24, 3.5]}
  - {id: r19, model: dot, start: [2.96, 0.5], goal: [3.10, 3.5]}
  - {id: r20, model: dot, start: [3.10, 0.5], goal: [2.96, 3.5]}
  - {id: r21, model: dot, start: [3.24, 0.5], goal: [2.82, 3.5]}
  - {id: r22, model: dot, start: [3.38, 0.5], goal: [2.68, 3.5]}
  - {id: r23, model: dot, start: [3.52, 0.5], goal: [2.54, 3.5]}
  - {id: r24, model: dot, start: [3.66, 0.5], goal: [2.40, 3.5]}
  - {id: r25, model: dot, start: [3.80, 0.5], goal: [2.26, 3.5]}
  - {id: r26, model: dot, start: [3.94, 0.5], goal: [2.12, 3.5]}
  - {id: r27, model: dot, start: [4.08, 0.5], goal: [1.98, 3.5]}
  - {id: r28, model: dot, start: [4.22, 0.5], goal: [1.84, 3.5]}
  - {id: r29, model: dot, start: [4.36, 0.5], goal: [1.70, 3.5]}
  - {id: r30, model: dot, start: [4.50, 0.5], goal: [1.56, 3.5]}
  - {id: r31, model: dot, start: [4.64, 0.5], goal: [1.42, 3.5]}
  - {id: r32, model: dot, start: [4.78, 0.5], goal: [1.28, 3.5]}
  - {id: r33, model: dot, start: [4.92, 0.5], goal: [1.14, 3.5]}
  - {id: r34, model: dot, start: [5.06, 0.5], goal: [1.00, 3.5]}
  - {id: r35, model: dot, start: [5.20, 0.5], goal: [0.86, 3.5]}
  - {id: r36, model: dot, start: [5.34, 0.5], goal: [0.72, 3.5]}
  - {id: r37, model: dot, start: [5.48, 0.5], goal: [0.58, 3.5]}
  - {id: r38, model: dot, start: [5.62, 0.5], goal: [0.44, 3.5]}
  - {id: r39, model: dot, start: [5.76, 0.5], goal: [0.30, 3.5]}
planner:
  time_limit: 3
  mode: focal
  focal:
    suboptimality: 1.5
