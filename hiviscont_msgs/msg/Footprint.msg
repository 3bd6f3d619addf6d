# Extent of an object resting on the table, in the robot base frame (metres, radians).
# length lies along the object's own x axis, which is turned by yaw about the vertical.
float64 length
float64 width
float64 height
float64 yaw
