# reports: figures and report documents, drawn from stored runs (added with the report work).
