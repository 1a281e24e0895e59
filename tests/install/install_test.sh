#!/usr/bin/env bash
# install_test.sh prefix|deb <build-dir> <work-dir> <version> <source-dir>
#   prefix: `cmake --install` into <work-dir>/prefix; checks the files, then runs the installed
#           binaries from outside the trees (--version, simulate, run with a rig file by name).
#   deb:    `cpack -G DEB`; checks the package's files and that its Depends are what the binaries
#           load and what scripts/install-deps.sh installs (the run-time halves of its packages).
set -euo pipefail
mode=$1 build=$2 work=$3 version=$4 src=$5
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work"
mkdir -p "$work"
gui=0
[[ -x "$build/app/smasense" ]] && gui=1

# The files an install holds, under root (a prefix, or an unpacked package's usr/).
check_files() {
    local root=$1
    local files=(bin/smasense-cli share/smasense/rigs/thesis-arduino.json share/smasense/rigs/simulated.json
                 share/smasense/params/thesis-table-3.1.json share/smasense/waveforms/thesis-full.json
                 share/doc/smasense/README.md share/doc/smasense/docs/recording-format.md)
    if ((gui)); then
        files+=(bin/smasense share/applications/smasense.desktop share/icons/hicolor/scalable/apps/smasense.svg
                share/metainfo/io.github.sma_selfsense.smasense.metainfo.xml)
        for s in 16 24 32 48 64 128 256; do files+=("share/icons/hicolor/${s}x${s}/apps/smasense.png"); done
    fi
    for f in "${files[@]}"; do [[ -s "$root/$f" ]] || fail "$root/$f is not installed"; done
    if ((gui)); then
        for s in 16 256; do
            # A PNG of that size: the signature, then IHDR's width (bytes 17-20, big-endian).
            local png="$root/share/icons/hicolor/${s}x${s}/apps/smasense.png"
            [[ "$(head -c 8 "$png" | od -An -tx1 | tr -d ' \n')" == 89504e470d0a1a0a ]] || fail "$png is not a PNG"
            [[ $((16#$(od -An -j16 -N4 -tx1 "$png" | tr -d ' \n'))) == "$s" ]] || fail "$png is not ${s} px wide"
        done
        grep -q '^Exec=smasense' "$root/share/applications/smasense.desktop" || fail "the desktop entry does not start smasense"
        grep -q "<release version=\"$version\"" "$root/share/metainfo/io.github.sma_selfsense.smasense.metainfo.xml" \
            || fail "the metainfo does not name version $version"
        if command -v appstreamcli > /dev/null; then
            appstreamcli validate --no-net "$root/share/metainfo/io.github.sma_selfsense.smasense.metainfo.xml" \
                || fail "appstreamcli validate refuses the metainfo"
        fi
    fi
}

if [[ $mode == prefix ]]; then
    cmake --install "$build" --prefix "$work/prefix" > "$work/install.log" || fail "cmake --install failed"
    p=$work/prefix
    check_files "$p"
    mkdir -p "$work/elsewhere"
    cd "$work/elsewhere"  # neither the build nor the source tree
    [[ "$("$p/bin/smasense-cli" --version)" == "smasense-cli $version" ]] || fail "smasense-cli --version is not $version"
    if ((gui)); then
        QT_QPA_PLATFORM=offscreen "$p/bin/smasense" --version | grep -q "$version" || fail "smasense --version is not $version"
    fi
    "$p/bin/smasense-cli" simulate --waveform square-2s --out sim.csv > sim.txt || fail "installed simulate failed"
    grep -q "^# app_version: $version\$" sim.csv || fail "the recording's header does not say app_version $version"
    [[ $(grep -vc '^#' sim.csv) -gt 100 ]] || fail "the installed simulate wrote too few rows"
    if ((gui)); then
        # A rig file by name: the installed one (rig_files.h), whatever the current directory.
        "$p/bin/smasense-cli" run --rig simulated-sensing --waveform square-2s --as-fast-as-possible --out run.csv \
            > run.txt || fail "installed run --rig simulated-sensing failed"
        grep -q "^# rig: $p/share/smasense/rigs/simulated-sensing.json\$" run.csv \
            || fail "run did not take the installed rig file: $(grep '^# rig:' run.csv)"
        grep -q "^# app_version: $version\$" run.csv || fail "the run's header does not say app_version $version"
    fi
    echo "install.prefix: $(find "$p" -type f | wc -l) files under $p; installed binaries run"
    exit 0
fi

[[ $mode == deb ]] || fail "mode must be prefix or deb"
(cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work" > cpack.log) || fail "cpack -G DEB failed (see $work/cpack.log)"
deb=$(ls "$work"/smasense_*.deb 2> /dev/null | head -1)
[[ -n "$deb" ]] || fail "cpack wrote no smasense_*.deb"
[[ "$(dpkg-deb -f "$deb" Version)" == "$version" ]] || fail "the package's version is not $version"
dpkg-deb -x "$deb" "$work/root"
check_files "$work/root/usr"
depends=$(dpkg-deb -f "$deb" Depends | tr ',' '\n' | sed 's/(.*)//; s/ //g' | grep -v '^$')

# 1. Every library an installed binary links belongs to a package the DEB depends on.
for b in "$work"/root/usr/bin/*; do
    for lib in $(objdump -p "$b" | awk '/NEEDED/{print $2}'); do
        path=$(ldd "$b" | awk -v l="$lib" '$1 == l {print $3}')
        [[ -n "$path" ]] || continue  # the dynamic loader itself
        pkg=$(dpkg -S "$(readlink -f "$path")" 2> /dev/null || dpkg -S "$path" 2> /dev/null || dpkg -S "/usr$path" 2> /dev/null) \
            || fail "no Debian package owns $path ($lib of $(basename "$b"))"
        pkg=${pkg%%:*}
        grep -qx "$pkg" <<< "$depends" || fail "$(basename "$b") links $lib of $pkg, which the package does not depend on"
    done
done
# 2. Every dependency is the run time of something scripts/install-deps.sh installs: the same
#    Debian source as one of its packages, or the compiler's run time (g++'s).
mapfile -t devs < <(sed -n '/^PACKAGES=(/,/^)/p' "$src/scripts/install-deps.sh" | sed '1d;$d' | tr ' ' '\n' | grep -v '^$')
sources=$(for d in "${devs[@]}"; do dpkg-query -W -f='${source:Package}\n' "$d" 2> /dev/null || true; done | sort -u)
for d in $depends; do
    case $d in libc6 | libstdc++6 | libgcc-s1) continue ;; esac
    s=$(dpkg-query -W -f='${source:Package}' "$d" 2> /dev/null) || fail "dependency $d is not a package of this system"
    grep -qx "$s" <<< "$sources" || fail "dependency $d (source $s) matches no package of scripts/install-deps.sh"
done
echo "install.deb: $(basename "$deb"), Depends: $(tr '\n' ' ' <<< "$depends")"
