# A room-scale Kinect frame (data/pcl/five_people.pcd: five people down a corridor, 1.5-10 m) through
# LCCP with the room settings of components/lccp/README.md ("Room-scale clouds", scale: room:
# depth-dependent voxels of 1.5 cm at 1 m, P2's seeds, nothing beyond 5 m, the floor removed); the segments as a
# picture in eval_out/room/. Ends by itself once the frame is segmented and drawn.
#   smx run scenarios/lccp_room.yaml
scenario: lccp_room
end_when_done: pcd
components:
  - name: pcd
    type: PcdProvider
    properties:
      path: data/pcl/five_people.pcd
      loop: false
      frame_id_from_file: true
      wait_for_subscribers: 1
    outputs: {cloud: /camera/points}
  - name: segmenter
    type: LccpSegmenter
    properties: {scale: room}  # what scale: auto (the default) chooses for this frame too
    inputs: {cloud: /camera/points}
    outputs:
      labels: /perception/lccp/labels
      segments: /perception/lccp/segments
  - name: pictures
    type: SegmentationPictures
    properties: {output_dir: eval_out/room}
    inputs: {labels: /perception/lccp/labels}
