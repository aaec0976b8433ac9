# SPDX-License-Identifier: GPL-3.0-or-later
# The surface_private method's kernel, plain C++ (cmake/MeshMarkKernels.cmake).
meshmark_method_kernel(surface_private)
