# control_msgs/JointTolerance: per-joint tolerances (0: the server's default, -1: none).
string name
float64 position
float64 velocity
float64 acceleration
