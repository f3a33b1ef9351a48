"""Multi-view object recognition with an HMM and odometry (paper 003: ../shared/papers/003_*.txt, section II).

One stage a module: `segmentation` (floor, walls, clusters from an RGB-D frame), `vfh` (the Viewpoint Feature
Histogram), `knn` (eq. 1 and 2), `database` (the polar aspect graph of every object), `tracker` (Kalman tracks in the
odometry frame, eq. 3), `hmm` (eq. 4-9 and the paper's two comparisons), and `pipeline` (the stages in order, as a
robot's recognition node runs them). numpy, scipy and Open3D only: no simulator, no ground truth.
"""
