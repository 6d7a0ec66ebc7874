# The paper's mount (Sec. 3.2): 0.4 m forward, 0.5 m up, tilted 30 degrees down. The D435
# recording itself was not made on a robot; its scene (a wall corner) shows no floor.
x: 0.4
y: 0.0
z: 0.5
roll: 0.0
pitch: 30.0
yaw: 0.0
