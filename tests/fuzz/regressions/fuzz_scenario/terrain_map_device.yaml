name: device
terrain: {map: /dev/zero}
start: {left: [0.0, 0.1, 0.0], right: [0.0, -0.1, 0.0]}
goal: {center: [1.0, 0.0], radius: 0.5}
