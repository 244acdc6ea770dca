"""Prints where, relative to the prefix argv[1], `cmake --install` puts the
Python package: the first directory under the prefix that this interpreter
searches (sys.path) among its sysconfig schemes' platlib, from the base
prefix, then from the prefix's parent (Debian's default scheme,
posix_local, names /usr/local/lib/python3.X/dist-packages from the base
/usr); else the posix_prefix scheme's, which then needs PYTHONPATH. Run by
python/CMakeLists.txt with the target Python."""
import os
import sys
import sysconfig

prefix = os.path.abspath(sys.argv[1])
default = sysconfig.get_default_scheme()
schemes = ["posix_prefix"] + sorted(
    s for s in sysconfig.get_scheme_names() if s not in ("posix_prefix",
                                                         default))
schemes.append(default)
searched = {os.path.abspath(p) for p in sys.path if p}


def platlib(scheme, base):
    try:
        return os.path.abspath(sysconfig.get_path(
            "platlib", scheme, vars={"base": base, "platbase": base}))
    except KeyError:
        return None


found = next((p for base in (prefix, os.path.dirname(prefix))
              for p in (platlib(s, base) for s in schemes)
              if p in searched and p.startswith(prefix + os.sep)),
             platlib("posix_prefix", prefix))
print(os.path.relpath(found, prefix))
