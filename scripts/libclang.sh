# shellcheck shell=bash
# find_libclang [DIR...]: prints the first libclang that bindgen (through clang-sys, with its
# `runtime` feature) would load, and returns 1 when there is none. It asks bindgen's question:
#  - file names libclang.so, libclang-*.so, libclang.so.*, libclang-*.so.*, but never
#    libclang-cpp (Debian's libclang-cpp14 is the C++ library, not the C API bindgen needs);
#  - a 64-bit ELF file (clang-sys reads the ELF class of each candidate the same way);
#  - where: the DIRs given (the tests use this), else LIBCLANG_PATH alone when it is set (a file
#    or a folder), else `llvm-config --prefix`/{bin,lib,lib64}, LD_LIBRARY_PATH, LIBRARY_PATH and
#    the usual folders /usr/local/llvm*/lib*, /usr/local/lib*, /usr/lib* and two levels below
#    them (which holds /usr/lib/llvm-*/lib and /usr/lib/x86_64-linux-gnu).
# Sourced by scripts/setup.sh and by tests/test_setup.py.

is_elf64() {
    [ -f "$1" ] && [ "$(head -c 5 "$1" 2>/dev/null | od -An -tx1 | tr -d ' \n')" = "7f454c4602" ]
}

libclang_in_dir() {
    local dir="$1" f name
    [ -d "$dir" ] || return 1
    for f in "$dir"/libclang.so "$dir"/libclang-*.so "$dir"/libclang.so.* "$dir"/libclang-*.so.*; do
        [ -e "$f" ] || continue
        name="$(basename "$f")"
        case "$name" in *-cpp.*) continue ;; esac
        if is_elf64 "$f"; then
            echo "$f"
            return 0
        fi
    done
    return 1
}

find_libclang() {
    local dirs=() d
    if [ "$#" -gt 0 ]; then
        dirs=("$@")
    elif [ -n "${LIBCLANG_PATH:-}" ]; then
        if [ -f "$LIBCLANG_PATH" ]; then
            case "$(basename "$LIBCLANG_PATH")" in
                *-cpp.*) ;;
                libclang.so | libclang-*.so | libclang.so.* | libclang-*.so.*)
                    if is_elf64 "$LIBCLANG_PATH"; then
                        echo "$LIBCLANG_PATH"
                        return 0
                    fi
                    ;;
            esac
            return 1
        else
            dirs=("$LIBCLANG_PATH")
        fi
    else
        local prefix
        if prefix="$("${LLVM_CONFIG_PATH:-llvm-config}" --prefix 2>/dev/null)"; then
            dirs+=("$prefix/bin" "$prefix/lib" "$prefix/lib64")
        fi
        local IFS=:
        for d in ${LD_LIBRARY_PATH:-} ${LIBRARY_PATH:-}; do dirs+=("$d"); done
        unset IFS
        shopt -s nullglob
        for d in /usr/local/llvm*/lib* /usr/local/lib*/*/* /usr/local/lib*/* /usr/local/lib* \
            /usr/lib*/*/* /usr/lib*/* /usr/lib*; do
            dirs+=("$d")
        done
        shopt -u nullglob
    fi
    for d in "${dirs[@]}"; do
        [ -n "$d" ] || continue
        if libclang_in_dir "$d"; then return 0; fi
    done
    return 1
}
