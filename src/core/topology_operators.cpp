// placeholder: filled in by the adaptivity work (issue 4)
