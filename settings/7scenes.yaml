%YAML:1.0
# Microsoft 7-Scenes (Kinect v1, 640x480, depth in millimetres) in the ORB-SLAM2 settings format,
# with the one thing that format cannot say: 7-Scenes depth is NOT registered to colour. The
# dataset gives only the depth camera (f = 585, principal point at the centre); the colour camera
# is the Kinect v1's RGB camera, f = 525, about 2.5 cm beside the depth camera. stillslam registers
# each depth image to the colour camera (DepthCamera.* keys) before sampling depth at keypoints.
#
# Checked on redkitchen frames 0-599 (the dataset's KinectFusion poses, ORB matches 8 frames
# apart, depth registered with these values): the median reprojection error of depth-lifted
# keypoints is 1.91 px with these values, 3.39 px with the dataset's 585-for-both; a free fit of
# (f, cx, cy, t) moved f only to 523.4 and lowered the error by less than 0.01 px.
# Usage: stillslam run --dataset DIR --settings settings/7scenes.yaml
Camera.fx: 525.0
Camera.fy: 525.0
Camera.cx: 320.0
Camera.cy: 240.0
Camera.k1: 0.0
Camera.k2: 0.0
Camera.p1: 0.0
Camera.p2: 0.0
Camera.k3: 0.0
Camera.width: 640
Camera.height: 480
Camera.fps: 30.0
Camera.bf: 40.0
Camera.RGB: 1
ThDepth: 40.0
DepthMapFactor: 1000.0

DepthCamera.fx: 585.0
DepthCamera.fy: 585.0
DepthCamera.cx: 320.0
DepthCamera.cy: 240.0
# Depth camera origin in the colour camera frame (metres): the RGB camera sits 2.5 cm to the
# depth camera's side on the Kinect v1 bar.
DepthCamera.tx: -0.025
DepthCamera.ty: 0.0
DepthCamera.tz: 0.0

ORBextractor.nFeatures: 1000
ORBextractor.scaleFactor: 1.2
ORBextractor.nLevels: 8
ORBextractor.iniThFAST: 20
ORBextractor.minThFAST: 7
