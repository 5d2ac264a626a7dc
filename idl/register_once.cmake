# Post-processes one fastddsgen 2.x <stem>TypeObject.cxx: the generated register<stem>Types()
# is called from every constructor (copies and moves included) of every generated type and
# re-adds all type objects of the file each time, which measured ~70 % of a composed mission's
# CPU. This makes its body run once per process (the factory keeps what it registered).
# usage: cmake -DIN=<stem>TypeObject.cxx -DOUT=<patched copy>.cxx -DSTEM=<stem> -P register_once.cmake
file(READ "${IN}" text)
set(signature "void register${STEM}Types()\n{")
string(FIND "${text}" "${signature}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "register_once: '${IN}' has no 'void register${STEM}Types()' "
                      "(fastddsgen output changed?)")
endif()
set(replacement
"// hyfcq: once per process (see idl/register_once.cmake). A flag, not std::call_once: a\n// re-entrant call from inside the body must return, not deadlock; the Get*Identifier()\n// functions create anything missing lazily, so an early return is harmless.\nvoid register${STEM}Types()\n{\n    static std::atomic<bool> registered{false};\n    if (registered.exchange(true)) return;")
string(REPLACE "${signature}" "${replacement}" text "${text}")
file(WRITE "${OUT}" "#include <atomic>\n${text}")
