#!/usr/bin/env bash
# A throwaway PostgreSQL cluster for the tests and the store benchmark: initdb in a temporary
# folder, a Unix socket only (listen_addresses=''), trust authentication, stopped and removed after.
#   pg_cluster.sh start  STATE [--durable]  initdb + start; writes STATE (see below)
#   pg_cluster.sh stop   STATE              fast stop and remove the cluster and STATE
#   pg_cluster.sh pause  STATE              fast stop, keep the data (a database that went down)
#   pg_cluster.sh resume STATE              start the paused cluster again, same socket and port
#   pg_cluster.sh createdb STATE NAME       a new database; prints its URI
# STATE holds shell-quoted KEY=VALUE lines that a test reads (tests/pg/pg_cluster.hpp) or sources:
#   uri, conninfo (libpq keyword form), sockdir, port, data, root, bindir, control (this script).
# Both of uri and conninfo name the database `postgres`; a test makes its own with createdb, so
# that tests running in parallel (ctest -j2) never share tables.
#
# initdb and postgres refuse to run as root, so as root they run as the `postgres` user (runuser)
# in a folder under /tmp that user owns (not under /root, which is mode 700); as anyone else they
# run directly. Tests use fsync=off (nothing here outlives the test); --durable keeps PostgreSQL's
# defaults, for the benchmark's write figures.
cd "$(dirname "$0")"
TR_SCRIPT=pg_cluster.sh
source ../../scripts/lib/common.sh

usage="usage: pg_cluster.sh start|stop|pause|resume STATE [--durable] | createdb STATE NAME"
[[ $# -ge 2 ]] || tr_die "missing arguments" "$usage"
action=$1 state=$2
shift 2
case $state in /*) ;; *) state=$OLDPWD/$state ;; esac  # relative to the caller's folder

# Debian installs the server outside PATH; PG_BINDIR chooses another one.
if [[ -z ${PG_BINDIR:-} ]]; then
  for d in /usr/lib/postgresql/*/bin; do [[ -x $d/initdb ]] && PG_BINDIR=$d; done
fi
[[ -n ${PG_BINDIR:-} && -x $PG_BINDIR/initdb ]] ||
  tr_die "no PostgreSQL server (initdb) under /usr/lib/postgresql/*/bin" \
    "install Debian's postgresql (scripts/setup.sh --tests does), or set PG_BINDIR"

if [[ $(id -u) -eq 0 ]]; then as_pg=(runuser -u postgres --); else as_pg=(); fi

pg_start() {  # root sockdir port durable: start the server, wait until it accepts connections
  local opts="-k $2 -c listen_addresses='' -p $3"
  [[ $4 == 1 ]] || opts+=" -c fsync=off -c synchronous_commit=off -c full_page_writes=off"
  "${as_pg[@]}" "$PG_BINDIR/pg_ctl" -D "$1/data" -l "$1/server.log" -o "$opts" -w -t 60 start >/dev/null
}

pg_stop() {  # root
  "${as_pg[@]}" "$PG_BINDIR/pg_ctl" -D "$1/data" -m fast -w -t 60 stop >/dev/null
}

read_state() {
  [[ -f $state ]] || tr_die "no cluster state file $state" "start the cluster first: pg_cluster.sh start $state"
  # shellcheck disable=SC1090
  source "$state"
}

case $action in
start)
  durable=0
  [[ ${1:-} == --durable ]] && durable=1
  # A state file left by a killed earlier run: that cluster goes first.
  if [[ -f $state ]]; then
    ( source "$state"; "${as_pg[@]}" "$PG_BINDIR/pg_ctl" -D "$data" -m immediate stop >/dev/null 2>&1 || true
      rm -rf "$root" ) || true
    rm -f "$state"
  fi
  tr_hint "could not make the cluster's folder under /tmp"
  root=$(mktemp -d /tmp/tumblerig-pg.XXXXXX)
  chmod 755 "$root"
  mkdir -m 700 "$root/data"
  mkdir -m 755 "$root/sock"
  [[ ${#as_pg[@]} -eq 0 ]] || chown -R postgres: "$root"
  tr_hint "initdb failed: see its message above"
  "${as_pg[@]}" "$PG_BINDIR/initdb" -D "$root/data" -A trust -U postgres -E UTF8 --locale=C -N >"$root/initdb.log" ||
    { cat "$root/initdb.log" >&2; rm -rf "$root"; tr_die "initdb failed" "see its log above"; }
  # The socket lives in this cluster's own folder, so any port is free of other clusters' sockets;
  # the port still keys the server's shared memory, so a busy one is retried with another.
  started=0
  for _ in 1 2 3 4 5 6 7 8; do
    port=$((20000 + RANDOM % 30000))
    if pg_start "$root" "$root/sock" "$port" "$durable" 2>>"$root/start.err"; then started=1; break; fi
  done
  if ((started == 0)); then
    cat "$root/start.err" "$root/server.log" >&2 2>/dev/null || true
    rm -rf "$root"
    tr_die "the cluster did not start on 8 ports" "see the server log above"
  fi
  mkdir -p "$(dirname "$state")"
  {  # single-quoted values (mktemp's names hold no quote): a shell sources them, C++ strips the quotes
    echo "uri='postgresql:///postgres?host=$root/sock&port=$port&user=postgres'"
    echo "conninfo='dbname=postgres host=$root/sock port=$port user=postgres'"
    echo "sockdir='$root/sock'"
    echo "port='$port'"
    echo "data='$root/data'"
    echo "root='$root'"
    echo "bindir='$PG_BINDIR'"
    echo "durable='$durable'"
    echo "control='$PWD/pg_cluster.sh'"
  } >"$state.tmp"
  mv "$state.tmp" "$state"
  echo "pg_cluster.sh: PostgreSQL $("$PG_BINDIR/postgres" --version | awk '{print $3}') on $root/sock port $port"
  ;;
stop)
  [[ -f $state ]] || exit 0  # nothing started (its setup failed): nothing to clean up
  read_state
  pg_stop "$root" 2>/dev/null || true  # a paused cluster is already down
  rm -rf "$root" "$state"
  ;;
pause)
  read_state
  tr_hint "pg_ctl stop failed: see its message above ($root/server.log)"
  pg_stop "$root"
  ;;
resume)
  read_state
  tr_hint "the cluster did not start again: see $root/server.log"
  pg_start "$root" "$sockdir" "$port" "$durable"
  ;;
createdb)
  [[ $# -ge 1 ]] || tr_die "createdb needs a database name" "$usage"
  read_state
  name=$1
  [[ $name =~ ^[a-z_][a-z0-9_]*$ ]] || tr_die "database name '$name' is not lower-case [a-z0-9_]" "$usage"
  tr_hint "createdb failed: is the cluster running? (pg_cluster.sh resume $state)"
  PGOPTIONS='-c client_min_messages=warning' "$bindir/psql" -X -q -v ON_ERROR_STOP=1 -h "$sockdir" -p "$port" -U postgres -d postgres \
    -c "DROP DATABASE IF EXISTS $name" -c "CREATE DATABASE $name" >/dev/null
  echo "postgresql:///$name?host=$sockdir&port=$port&user=postgres"
  ;;
*)
  tr_die "unknown action '$action'" "$usage"
  ;;
esac
