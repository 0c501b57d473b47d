# PCL adapter (filled in by the deformation issue)
