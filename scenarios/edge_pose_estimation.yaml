# Edge-based pose estimation (issue 7, section 6.2 of Jorgensen, Buch, Kraft): the milk carton
# (data/pcl/milk_color.pcd, its frame at its centroid) found in the Kinect cloud it was cut
# from. The PoseEstimator runs section 6.2's edge detection itself (ECSAD at 15 mm on 3 mm voxels, the
# shipped forest config/models/ecsad_edges.yml.gz, non-maximum suppression), matches the edges, RANSAC,
# ICP; it publishes the pose, the scene's edge features and an overlay cloud, and writes
# eval_out/edge_pose/pose_<seq>.png (scene grey, aligned model green, edges red). The table plane is
# removed first (remove_plane, within 5 mm; not in the paper, whose laser scans have no table): 90,000 of
# the scene's 121,000 voxels go, and the time a cloud from ~1 s to ~0.3 s (smx eval ecsad-pose compares).
#   smx run scenarios/edge_pose_estimation.yaml
#   smx topic echo /pose/milk                       # from another terminal: the ObjectPose messages
#   smx view /pose/overlay --out overlay.png        # the overlay, from any machine of the domain
scenario: edge_pose_estimation
components:
  - name: pcd
    type: PcdProvider
    properties:
      path: data/pcl/milk_cartoon_all_small_clorox.pcd
      rate_hz: 0.2
      wait_for_subscribers: 1
    outputs: {cloud: /pose/points}
  - name: pose
    type: PoseEstimator
    properties:
      model_file: data/pcl/milk_color.pcd
      features: edges
      remove_plane: 0.005
      picture_dir: eval_out/edge_pose
    inputs: {cloud: /pose/points}
    outputs: {pose: /pose/milk, overlay: /pose/overlay, edges: /pose/edges}
