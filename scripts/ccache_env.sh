# Sourced by scripts/test.sh and scripts/run.sh: the compiler cache (ccache, CMakeLists.txt)
# outlives the clone, in /var/cache/nadc/ccache; $CCACHE_DIR, if set, wins.
if [ -z "${CCACHE_DIR:-}" ] && mkdir -p /var/cache/nadc/ccache 2>/dev/null; then
  export CCACHE_DIR=/var/cache/nadc/ccache
fi
