# Validation: theory models (C++, GSL) and the analysis of run outputs (Python; ParaView).
add_subdirectory(theory)
add_subdirectory(analysis)
add_subdirectory(study)
add_subdirectory(report)
add_subdirectory(paraview)
