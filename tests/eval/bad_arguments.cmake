# cmake -DSMX_EVAL=<smx_eval> -DWORK_DIR=<dir> -DSOURCE_DIR=<repo> -P bad_arguments.cmake
# A glob that matches nothing and a malformed scene file: each a one-line error naming it, exit 2.
file(MAKE_DIRECTORY ${WORK_DIR})

function(expect_exit2 what needle)
  execute_process(COMMAND ${SMX_EVAL} ${ARGN} --out ${WORK_DIR}/out
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 20)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "${what}: exit ${rc}, expected 2\nstdout: ${out}\nstderr: ${err}")
  endif()
  string(FIND "${err}" "${needle}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${what}: the error does not name '${needle}': ${err}")
  endif()
  message(STATUS "${what}: exit 2: ${err}")
endfunction()

expect_exit2("glob matching nothing" "${WORK_DIR}/none_*.yaml" push-verification --seeds 1 --scenes "${WORK_DIR}/none_*.yaml")

file(WRITE ${WORK_DIR}/bad_scene.yaml "name: bad\nobjects:\n  - id: 1\n    shapes:\n      - {type: pyramid}\n")
expect_exit2("malformed scene file" "${WORK_DIR}/bad_scene.yaml" push-verification --seeds 1 --scenes "${WORK_DIR}/bad_scene.yaml")

# visual-collision: a scene without a grasp to place the hand by, and a glob matching nothing.
expect_exit2("visual collision, scene without a successful grasp" "has no grasp with expect: success"
  visual-collision --trials 1 --scenes "${SOURCE_DIR}/config/scenes/two_boxes.yaml")
expect_exit2("visual collision, glob matching nothing" "${WORK_DIR}/none_*.yaml"
  visual-collision --trials 1 --scenes "${WORK_DIR}/none_*.yaml")
expect_exit2("visual collision, unknown detector parameter" "--detector region=0.1: expected name=number"
  visual-collision --trials 1 --detector region=0.1)
expect_exit2("visual collision, detector value not a number" "--detector min_flow_difference=x"
  visual-collision --trials 1 --detector min_flow_difference=x)
expect_exit2("sec learning, noise out of range" "--noise"
  sec-learning --noise 20)
