# cmake -DIN=<gencpp header> -DOUT=<header> -DPACKAGE=<ros package> -DNAMESPACE=<c++ namespace>
#   -P RenameMessageNamespace.cmake
# Moves a gencpp header's C++ names from namespace PACKAGE to NAMESPACE. Our ROS package is
# called skelgraph, as is the library's namespace, and the message SkeletonGraph would clash
# with the library's struct of that name. Only the C++ spelling changes: the type's name on
# the wire ("skelgraph/SkeletonGraph"), its definition and MD5 sum stay as generated.
file(READ ${IN} text)
string(REPLACE "namespace ${PACKAGE}\n" "namespace ${NAMESPACE}\n" text "${text}")
string(REPLACE "::${PACKAGE}::" "::${NAMESPACE}::" text "${text}")
string(REPLACE "#include <${PACKAGE}/" "#include <${NAMESPACE}/" text "${text}")
file(WRITE ${OUT}.tmp "${text}")
file(RENAME ${OUT}.tmp ${OUT})
