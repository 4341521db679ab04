# Source me (bash): `source scripts/env.sh`. Puts this workspace's ROS 2 environment in the
# current shell: ROS 2 Jazzy from /opt/ros/jazzy when present, the .venv, the colcon install
# space, and DDS discovery confined to this machine.
#
# Discovery: ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST (only 127.0.0.1; no multicast off the
# machine) unless you set it yourself before sourcing, e.g. ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET
# on a robot network. ROS_DOMAIN_ID defaults to 37; set your own to keep graphs apart.
#
# Fast DDS profile: FASTRTPS_DEFAULT_PROFILES_FILE (the variable Fast DDS 2.14, Jazzy's, reads)
# points at scripts/fastdds_profile.xml unless you set your own: participants re-announce
# themselves every 0.25 s instead of 3 s, so one started before the others meets them sooner,
# and reliable writers send heartbeats every 0.1 s instead of 3 s, so missed samples are
# repaired sooner.
# It sets no address or transport; the discovery range above still decides where DDS talks.

_cpg_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

if [ -f /opt/ros/jazzy/setup.bash ]; then
  # shellcheck disable=SC1091
  source /opt/ros/jazzy/setup.bash
fi

if [ -f "$_cpg_root/.venv/bin/activate" ]; then
  VIRTUAL_ENV_DISABLE_PROMPT=1
  # shellcheck disable=SC1091
  source "$_cpg_root/.venv/bin/activate"
  if [ ! -f /opt/ros/jazzy/setup.bash ]; then
    # PyPI wheels install the ROS packages into the venv prefix itself.
    case ":${AMENT_PREFIX_PATH:-}:" in *":$VIRTUAL_ENV:"*) ;;
      *) export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}" ;; esac
    case ":${CMAKE_PREFIX_PATH:-}:" in *":$VIRTUAL_ENV:"*) ;;
      *) export CMAKE_PREFIX_PATH="$VIRTUAL_ENV${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}" ;; esac
  fi
fi

if [ -f "$_cpg_root/install/setup.bash" ]; then
  # shellcheck disable=SC1091
  source "$_cpg_root/install/setup.bash"
fi

export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-37}"
export RMW_IMPLEMENTATION="${RMW_IMPLEMENTATION:-rmw_fastrtps_cpp}"
export FASTRTPS_DEFAULT_PROFILES_FILE="${FASTRTPS_DEFAULT_PROFILES_FILE:-$_cpg_root/scripts/fastdds_profile.xml}"
# Matplotlib must not look for a display.
export MPLBACKEND="${MPLBACKEND:-Agg}"
unset _cpg_root
