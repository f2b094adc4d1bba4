"""The video perception provider: pointing recognition from camera images (issue 5).

Pure-Python parts (no extra needed): geometry, pointing lines, gesture timing, voting,
scoring, the pipeline, detections from a file and the synthetic benchmark. The camera /
video provider, mediapipe keypoints and annotation need the `vision` extra
(`pip install "dialog-agent[vision]"`) and import cv2/mediapipe only when used.
"""
