# Sourced by scripts/test and scripts/walk: claim a ROS_DOMAIN_ID no other run of this
# workspace's scripts on this machine holds, so two graphs never see each other.
#
#   claim_ros_domain FIRST   exports ROS_DOMAIN_ID: FIRST if free, else the next free one in
#                            1..100 (wrapping), and keeps it claimed until the calling
#                            script exits.
#
# A claim is an flock on ${TMPDIR:-/tmp}/cpg-ros-domain-ID.lock held by an open file
# descriptor of the script (and of the processes it starts); the kernel drops it when the last
# of them exits, so a killed run leaves nothing to clean up. Runs that set ROS_DOMAIN_ID
# themselves (another tool, a user) are not seen by this; choose apart from 1..100 there.
claim_ros_domain() {
  local first=$1 k id
  for k in $(seq 0 99); do
    id=$(( (first - 1 + k) % 100 + 1 ))
    exec {_cpg_domain_fd}>"${TMPDIR:-/tmp}/cpg-ros-domain-$id.lock"
    if flock -n "$_cpg_domain_fd"; then
      export ROS_DOMAIN_ID=$id
      return 0
    fi
    exec {_cpg_domain_fd}>&-
  done
  echo "no free ROS_DOMAIN_ID in 1..100 (every one is claimed by a running test or walk)" >&2
  return 1
}
