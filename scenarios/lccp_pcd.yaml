# A recorded Kinect cloud (data/pcl/, PCL's test data) through LCCP with ground-plane
# removal, as in the LCCP paper's robot application; pictures of the segments in eval_out/pcd/.
#   smx run scenarios/lccp_pcd.yaml
scenario: lccp_pcd
components:
  - name: pcd
    type: PcdProvider
    properties:
      path: data/pcl/milk_cartoon_all_small_clorox.pcd
      rate_hz: 0.2
      wait_for_subscribers: 1
    outputs: {cloud: /camera/points}
  - name: segmenter
    type: LccpSegmenter
    properties:
      preset: P1
      remove_ground_plane: true
    inputs: {cloud: /camera/points}
    outputs:
      labels: /perception/lccp/labels
      segments: /perception/lccp/segments
  - name: pictures
    type: SegmentationPictures
    properties:
      output_dir: eval_out/pcd
    inputs: {labels: /perception/lccp/labels}
