"""Business operations on a database session, shared by the JSON API and the HTML pages.

Services take a SQLAlchemy ``Session`` and plain values, and raise the domain errors of
``app.services.errors``; they know nothing about HTTP. The caller owns the transaction.
"""
