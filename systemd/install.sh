#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
#
# install.sh install|uninstall: what 'make install' and 'make uninstall' do. It owns the list of
# installed files and how they are adapted to the installed paths: the @...@ paths in the units,
# and the 'dbc = "...";' line of the configuration, which in the source tree is relative to the
# configuration's directory and in the installed copy becomes the absolute path of the installed
# DBC. It never overwrites an existing configuration, and uninstall removes exactly what install
# recorded in its manifest (DATADIR/suspd/install-manifest, one 'sha256 path' a line), keeping a
# configuration that was changed since. It does not enable, start or reload units: that is the
# administrator's (or the package's) business. DESTDIR is honoured throughout.
#
# Environment (from the Makefile): B DESTDIR PREFIX BINDIR SBINDIR DATADIR MANDIR COMPLETIONDIR DOCDIR
# SYSCONFDIR SYSTEMDUNITDIR INSTALL. For tests only: SUSPD_INSTALL_CONF and SUSPD_INSTALL_DBC replace the
# configuration and the DBC taken from the source tree.
# Exit status: 0 done, 1 failure (message on stderr), 2 usage.
set -u
set -o pipefail

top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
PREFIX=${PREFIX:-/usr/local}
BINDIR=${BINDIR:-$PREFIX/bin}
SBINDIR=${SBINDIR:-$PREFIX/sbin}
DATADIR=${DATADIR:-$PREFIX/share}
MANDIR=${MANDIR:-$DATADIR/man}
COMPLETIONDIR=${COMPLETIONDIR:-$DATADIR/bash-completion/completions}
DOCDIR=${DOCDIR:-$DATADIR/doc/suspd}
if [ -z "${SYSCONFDIR:-}" ]; then
	if [ "$PREFIX" = /usr ]; then SYSCONFDIR=/etc; else SYSCONFDIR=$PREFIX/etc; fi
fi
SYSTEMDUNITDIR=${SYSTEMDUNITDIR:-/lib/systemd/system}
DESTDIR=${DESTDIR:-}
INSTALL=${INSTALL:-install}
B=${B:-build/host}
case $B in /*) ;; *) B=$top/$B ;; esac
conf_src=${SUSPD_INSTALL_CONF:-$top/config/suspd.conf}
dbc_src=${SUSPD_INSTALL_DBC:-$top/dbc/suspension.dbc}

conf_dst=$SYSCONFDIR/suspd/suspd.conf
dbc_dst=$DATADIR/suspd/suspension.dbc
manifest=$DATADIR/suspd/install-manifest
dropin_dst=$DATADIR/suspd/bus-off-restart.conf
units=(suspd.service suspd@.service)

die()
{
	echo "install.sh: $*" >&2
	exit 1
}

for v in PREFIX BINDIR SBINDIR DATADIR MANDIR COMPLETIONDIR DOCDIR SYSCONFDIR SYSTEMDUNITDIR; do
	case ${!v} in
	/*) ;;
	*) die "$v must be an absolute path, not '${!v}'" ;;
	esac
done

# sed replacement text: escape the delimiter, '&' and backslashes.
sed_quote()
{
	printf '%s' "$1" | sed -e 's/[\\|&]/\\&/g'
}

# The units with the installed paths; fails when a placeholder is left.
gen_unit()
{
	sed -e "s|@SBINDIR@|$(sed_quote "$SBINDIR")|g" -e "s|@BINDIR@|$(sed_quote "$BINDIR")|g" \
		-e "s|@SYSCONFDIR@|$(sed_quote "$SYSCONFDIR")|g" \
		-e "s|@DATADIR@|$(sed_quote "$DATADIR")|g" -e "s|@PREFIX@|$(sed_quote "$PREFIX")|g" \
		"$top/systemd/$1" >"$2" || return 1
	if grep -nE '@[A-Z_]+@' "$2" >&2; then
		echo "install.sh: systemd/$1: placeholder left after substitution" >&2
		return 1
	fi
}

# The configuration as installed: its 'dbc = "...";' line names the installed DBC. No such line
# yet: copied as it is.
gen_conf()
{
	sed -E "s|^([[:space:]]*dbc[[:space:]]*=[[:space:]]*)\"[^\"]*\"([[:space:]]*;)|\1\"$(sed_quote "$dbc_dst")\"\2|" \
		"$conf_src" >"$1"
}

sum()
{
	sha256sum "$1" | cut -d' ' -f1
}

# put MODE SRC DST: install SRC as DST (a path without DESTDIR) and record it in the manifest.
put()
{
	local mode=$1 src=$2 dst=$3
	$INSTALL -d -m 0755 "$DESTDIR$(dirname "$dst")" || die "cannot create $DESTDIR$(dirname "$dst")"
	$INSTALL -m "$mode" "$src" "$DESTDIR$dst" || die "cannot install $DESTDIR$dst"
	printf '%s %s\n' "$(sum "$DESTDIR$dst")" "$dst" >>"$tmp/manifest"
	echo "  $DESTDIR$dst"
}

do_install()
{
	local f sec name old

	[ -x "$B/bin/suspd" ] || die "$B/bin/suspd is not built (run make)"
	[ -r "$conf_src" ] || die "no configuration at $conf_src"
	[ -r "$dbc_src" ] || die "no DBC at $dbc_src"
	: >"$tmp/manifest"

	put 0755 "$B/bin/suspd" "$SBINDIR/suspd"
	for f in suspd-dbc suspctl; do
		[ -x "$B/bin/$f" ] && put 0755 "$B/bin/$f" "$BINDIR/$f"
	done
	for f in "${units[@]}"; do
		gen_unit "$f" "$tmp/$f" || exit 1
		put 0644 "$tmp/$f" "$SYSTEMDUNITDIR/$f"
	done
	put 0644 "$dbc_src" "$dbc_dst"
	put 0644 "$top/systemd/bus-off-restart.conf" "$dropin_dst"
	for f in "$top"/docs/man/*.[1-8]; do
		[ -f "$f" ] || continue
		name=$(basename "$f")
		sec=${name##*.}
		put 0644 "$f" "$MANDIR/man$sec/$name"
	done
	# One completion script, under each program's name (bash-completion loads by name).
	for f in suspd suspd-dbc suspctl; do
		put 0644 "$top/completion/suspd-tools.bash" "$COMPLETIONDIR/$f"
	done
	# The documentation suspd(8) and suspd.conf(5) point to, and the example drop-ins.
	for f in "$top"/README.md "$top"/docs/*.md; do
		[ -f "$f" ] && put 0644 "$f" "$DOCDIR/$(basename "$f")"
	done
	for f in "$top"/config/examples/*.conf; do
		[ -f "$f" ] && put 0644 "$f" "$DOCDIR/examples/$(basename "$f")"
	done

	gen_conf "$tmp/suspd.conf" || die "cannot adapt $conf_src"
	if [ -e "$DESTDIR$conf_dst" ]; then
		# Not ours to replace. Still ours to remove if an earlier install recorded it unchanged.
		old=$(grep -E " $conf_dst\$" "$DESTDIR$manifest" 2>/dev/null | head -n 1)
		[ -n "$old" ] && printf '%s\n' "$old" >>"$tmp/manifest"
		if cmp -s "$tmp/suspd.conf" "$DESTDIR$conf_dst"; then
			echo "  $DESTDIR$conf_dst (already up to date)"
		else
			echo "install.sh: note: kept the existing $DESTDIR$conf_dst; the shipped one differs" \
				"(compare with $conf_src)" >&2
		fi
	else
		put 0644 "$tmp/suspd.conf" "$conf_dst"
	fi

	$INSTALL -d -m 0755 "$DESTDIR$(dirname "$manifest")" || die "cannot create the manifest's directory"
	$INSTALL -m 0644 "$tmp/manifest" "$DESTDIR$manifest" || die "cannot write $DESTDIR$manifest"
	if [ -z "$DESTDIR" ]; then
		echo "installed; now: systemctl daemon-reload && systemctl enable --now suspd.service" \
			"(or suspd@IFACE.service)"
	fi
}

# Without a manifest (an install from before it existed, or none at all): the files install would
# put there now, the configuration only if identical to what install would write.
guess_manifest()
{
	local f
	for f in "$SBINDIR/suspd" "$BINDIR/suspd-dbc" "$BINDIR/suspctl" "$dbc_dst" "$dropin_dst" \
		"$COMPLETIONDIR/suspd" "$COMPLETIONDIR/suspd-dbc" "$COMPLETIONDIR/suspctl"; do
		[ -e "$DESTDIR$f" ] && printf '%s %s\n' - "$f"
	done
	for f in "${units[@]}"; do
		[ -e "$DESTDIR$SYSTEMDUNITDIR/$f" ] && printf '%s %s\n' - "$SYSTEMDUNITDIR/$f"
	done
	for f in "$top"/docs/man/*.[1-8]; do
		[ -f "$f" ] || continue
		f=$(basename "$f")
		[ -e "$DESTDIR$MANDIR/man${f##*.}/$f" ] && printf '%s %s\n' - "$MANDIR/man${f##*.}/$f"
	done
	for f in "$top"/README.md "$top"/docs/*.md; do
		f=$DOCDIR/$(basename "$f")
		[ -e "$DESTDIR$f" ] && printf '%s %s\n' - "$f"
	done
	for f in "$top"/config/examples/*.conf; do
		f=$DOCDIR/examples/$(basename "$f")
		[ -e "$DESTDIR$f" ] && printf '%s %s\n' - "$f"
	done
	if [ -e "$DESTDIR$conf_dst" ] && [ -r "$conf_src" ] && gen_conf "$tmp/suspd.conf"; then
		printf '%s %s\n' "$(sum "$tmp/suspd.conf")" "$conf_dst"
	fi
}

do_uninstall()
{
	local want path d

	if [ -r "$DESTDIR$manifest" ]; then
		cp "$DESTDIR$manifest" "$tmp/manifest"
	else
		echo "install.sh: note: no manifest at $DESTDIR$manifest; removing the files install would put there" >&2
		guess_manifest >"$tmp/manifest"
	fi
	while read -r want path; do
		[ -n "$path" ] || continue
		[ -e "$DESTDIR$path" ] || [ -L "$DESTDIR$path" ] || continue
		if [ "$path" = "$conf_dst" ] && [ "$want" != "$(sum "$DESTDIR$path")" ]; then
			echo "install.sh: note: kept $DESTDIR$path: it was changed after install" >&2
			continue
		fi
		rm -f "$DESTDIR$path" || die "cannot remove $DESTDIR$path"
		echo "  removed $DESTDIR$path"
	done <"$tmp/manifest"
	rm -f "$DESTDIR$manifest"
	# Only the directories that are ours; a kept configuration keeps its directory.
	for d in "$SYSCONFDIR/suspd" "$DATADIR/suspd"; do
		[ -d "$DESTDIR$d" ] && rmdir "$DESTDIR$d" 2>/dev/null
	done
	return 0
}

tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
case ${1:-} in
install) do_install ;;
uninstall) do_uninstall ;;
*)
	echo "usage: install.sh install|uninstall" >&2
	exit 2
	;;
esac
