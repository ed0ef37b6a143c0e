# an empty scene file: only a comment
