"""The geom HTTP service: FastAPI app in :mod:`service.main` (``service.main:app``)."""
