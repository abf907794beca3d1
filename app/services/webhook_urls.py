"""Webhook URLs: which ones the sender can build a request for, and which addresses it may
connect to.

A URL is checked twice. At registration, for its form: ``httpx`` must be able to build a
request from it, and its host must be a DNS name or an IP address (``parsed_url``). At send
time, for where it leads: the name is resolved, and every address is put to
``AddressPolicy`` (loopback, private, link-local, multicast, unspecified and the service's
own addresses are refused unless the terminal opts in), so that a webhook cannot be turned
against the terminal's own network. The sender then connects to the address that was
checked, not to a second lookup of the name, so DNS rebinding cannot switch it.
"""

from __future__ import annotations

import functools
import ipaddress
import re
import socket
from collections.abc import Iterable
from dataclasses import dataclass, field

import httpx

URL_MAX_LENGTH = 2000

IPAddress = ipaddress.IPv4Address | ipaddress.IPv6Address

# One DNS label, as sent (IDNA already applied): letters, digits, inner hyphens.
_LABEL = re.compile(r"(?!-)[a-z0-9-]{1,63}(?<!-)\Z")
# Spaces, control characters and anything else that would break the request line.
_UNSAFE = re.compile(r"[\x00-\x20\x7f-\x9f\s]")


class UnusableUrl(ValueError):
    """The URL cannot be sent to; the message is the reason, for the ``url`` field."""


def parsed_url(text: str) -> httpx.URL:
    """``text`` as the URL the sender will POST to, or ``UnusableUrl`` saying why not."""
    if not text or len(text) > URL_MAX_LENGTH:
        raise UnusableUrl(f"must be 1 to {URL_MAX_LENGTH} characters")
    if _UNSAFE.search(text):
        raise UnusableUrl("must not contain spaces, line breaks or control characters")
    try:
        url = httpx.URL(text)
        host = url.raw_host.decode("ascii")
        port = url.port
    except Exception:
        # httpx's own errors (InvalidURL, IDNA errors) and whatever else it raises.
        raise UnusableUrl("is not a valid URL") from None
    if url.scheme not in ("http", "https") or not host:
        raise UnusableUrl("must be an http:// or https:// address with a host")
    if url.userinfo:
        raise UnusableUrl("must not contain a user name or password; the secret signs each delivery")
    if port is not None and not 1 <= port <= 65535:
        raise UnusableUrl("has a port outside 1 to 65535")
    if not _is_ip_literal(host) and not _is_dns_name(host):
        raise UnusableUrl("has a host that is neither a DNS name nor an IP address")
    return url


def _is_ip_literal(host: str) -> bool:
    try:
        ipaddress.ip_address(host.strip("[]"))
    except ValueError:
        return False
    return True


def _is_dns_name(host: str) -> bool:
    labels = host.lower().removesuffix(".").split(".")
    return len(host) <= 253 and all(_LABEL.match(label) for label in labels)


def port_of(url: httpx.URL) -> int:
    return url.port or (443 if url.scheme == "https" else 80)


@functools.lru_cache(maxsize=8)
def parse_ports(text: str) -> frozenset[int]:
    """``"80,443,8000-8099"`` as a set of ports; a ``ValueError`` naming the bad part."""
    ports: set[int] = set()
    for part in (piece.strip() for piece in text.split(",")):
        if not part:
            continue
        low, _, high = part.partition("-")
        try:
            first, last = int(low), int(high or low)
        except ValueError:
            raise ValueError(f"{part!r} is not a port or a range of ports such as 8000-8099") from None
        if not 1 <= first <= last <= 65535:
            raise ValueError(f"{part!r} is outside 1 to 65535")
        ports.update(range(first, last + 1))
    return frozenset(ports)


def _plain(address: IPAddress) -> IPAddress:
    """An IPv4-mapped IPv6 address (``::ffff:127.0.0.1``) as the IPv4 address it stands for."""
    if isinstance(address, ipaddress.IPv6Address) and address.ipv4_mapped is not None:
        return address.ipv4_mapped
    return address


@dataclass(frozen=True)
class AddressPolicy:
    """Where the sender may connect. ``allow_private`` opts in to the terminal's own network
    (and loopback); the service's own addresses stay refused unless it is set."""

    allowed_ports: frozenset[int] = frozenset({80, 443})
    allow_private: bool = False
    own_addresses: frozenset[IPAddress] = field(default_factory=frozenset)

    @classmethod
    def from_settings(cls, settings) -> "AddressPolicy":
        return cls(
            allowed_ports=parse_ports(settings.webhook_allowed_ports),
            allow_private=settings.webhook_allow_private,
            own_addresses=frozenset() if settings.webhook_allow_private else own_addresses(),
        )

    def refusal(self, address: IPAddress) -> str | None:
        """Why the sender must not connect to ``address``; None if it may."""
        address = _plain(address)
        if self.allow_private:
            return None
        if address in self.own_addresses:
            return "the address is this service's own"
        if not address.is_global or address.is_multicast or address.is_unspecified or address.is_loopback:
            return "the address is not public"
        return None

    def port_refusal(self, port: int) -> str | None:
        if port in self.allowed_ports:
            return None
        return f"port {port} is not allowed (ROLLOVER_WEBHOOK_ALLOWED_PORTS: {_ports_words(self.allowed_ports)})"


def _ports_words(ports: Iterable[int]) -> str:
    ports = sorted(ports)
    return ", ".join(map(str, ports[:5])) + (", ..." if len(ports) > 5 else "")


@functools.lru_cache(maxsize=1)
def own_addresses() -> frozenset[IPAddress]:
    """The addresses this machine's name resolves to: the service must not call itself."""
    found: set[IPAddress] = set()
    for name in {socket.gethostname(), socket.getfqdn()}:
        try:
            found.update(_plain(ipaddress.ip_address(info[4][0].split("%")[0]))
                         for info in socket.getaddrinfo(name, None, proto=socket.IPPROTO_TCP))
        except (OSError, UnicodeError, ValueError):
            continue
    return frozenset(found)


class RefusedAddress(Exception):
    """The URL leads where the sender may not go; the message is for the admin."""


def registration_refusal(url: httpx.URL, policy: AddressPolicy) -> str | None:
    """What can be told of a URL before any lookup: its port, and its host if that is an
    address in any numeric spelling (``2130706433``, ``0x7f000001``, ``127.1``). Names
    are judged when the sender resolves them."""
    port = port_of(url)
    if refusal := policy.port_refusal(port):
        return refusal
    try:
        answers = socket.getaddrinfo(url.host, port, type=socket.SOCK_STREAM, flags=socket.AI_NUMERICHOST)
    except (OSError, UnicodeError):
        return None  # a name
    for info in answers:
        if refusal := policy.refusal(ipaddress.ip_address(info[4][0].split("%")[0])):
            return refusal + " (ROLLOVER_WEBHOOK_ALLOW_PRIVATE)"
    return None


def resolve(host: str, port: int, policy: AddressPolicy, *, getaddrinfo=None) -> IPAddress:
    """The address to connect to for ``host``: resolved once, every answer checked.

    Any refused answer refuses the whole name, so that a name cannot mix a public address
    with an internal one and hope for the second. ``getaddrinfo`` resolves numeric spellings
    (``2130706433``, ``0x7f000001``, ``127.1``) the way the C library does, so they are
    judged as the address they are.
    """
    if refusal := policy.port_refusal(port):
        raise RefusedAddress(refusal)
    try:
        answers = (getaddrinfo or socket.getaddrinfo)(host.strip("[]"), port, type=socket.SOCK_STREAM)
    except (OSError, UnicodeError) as error:
        raise socket.gaierror(str(error)) from error
    addresses = [ipaddress.ip_address(info[4][0].split("%")[0]) for info in answers]
    if not addresses:
        raise socket.gaierror(f"no address for {host}")
    for address in addresses:
        if refusal := policy.refusal(address):
            raise RefusedAddress(refusal)
    return addresses[0]
