# One object segmented from one camera view.
string id                          # unique within the view, e.g. "pick_camera/3"
string camera                      # camera the object was seen in
sensor_msgs/RegionOfInterest box   # axis-aligned pixel box
sensor_msgs/Image mask             # mono8, full image size, 255 inside the object
sensor_msgs/Image crop_object      # rgb8, the box region with everything but the object blacked out
sensor_msgs/Image crop_context     # rgb8, the same box region, unmasked (FALCON's second input)
geometry_msgs/Point centroid       # 3-D centre of the object in the robot base frame (metres)
Footprint footprint                # table footprint and height above the table
float32 confidence                 # segmenter's confidence in [0, 1]
