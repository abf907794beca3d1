"""Who the client is: the TCP peer, unless the peer is a proxy the deployment trusts.

By default no forwarded header is believed, since anyone can send one. With
``ROLLOVER_TRUSTED_PROXIES`` (addresses or networks, comma-separated), a request whose peer is
one of them has its client taken from ``X-Forwarded-For``: walking from the right, each hop
that is a trusted proxy is skipped, and the first that is not is the client. A client can
prepend whatever it likes, but not what the proxies append after it.

The request's ``client`` is replaced by that address, so the login throttle, the logs and
``/metrics`` all see the same one, and ``scope["state"]["via_proxy"]`` says a proxy passed it
on: then loopback no longer means "on this machine" (app/metrics.py).
"""

from __future__ import annotations

import ipaddress
from dataclasses import dataclass

from starlette.types import ASGIApp, Receive, Scope, Send

IpNetwork = ipaddress.IPv4Network | ipaddress.IPv6Network


def _address(text: str) -> ipaddress.IPv4Address | ipaddress.IPv6Address | None:
    try:
        address = ipaddress.ip_address(text.strip().strip("[]"))
    except ValueError:
        return None
    # An IPv4-mapped IPv6 peer (::ffff:127.0.0.1) is the IPv4 address it carries.
    return getattr(address, "ipv4_mapped", None) or address


@dataclass(frozen=True)
class TrustedProxies:
    networks: tuple[IpNetwork, ...] = ()

    @classmethod
    def parse(cls, text: str) -> "TrustedProxies":
        """From ``"127.0.0.1, 10.0.0.0/8"``; ValueError names an entry that is neither."""
        networks = []
        for entry in (part.strip() for part in (text or "").split(",")):
            if not entry:
                continue
            try:
                networks.append(ipaddress.ip_network(entry, strict=False))
            except ValueError:
                raise ValueError(f"{entry!r} is not an IP address or network") from None
        return cls(tuple(networks))

    def __bool__(self) -> bool:
        return bool(self.networks)

    def trusts(self, host: str | None) -> bool:
        address = _address(host) if host else None
        return address is not None and any(address in network for network in self.networks)


def client_address(peer: str, forwarded_for: str | None, proxies: TrustedProxies) -> str:
    """The client of a request from ``peer`` with this ``X-Forwarded-For`` (None: absent)."""
    if not proxies.trusts(peer) or not forwarded_for:
        return peer
    client = peer
    for hop in reversed([part.strip() for part in forwarded_for.split(",")]):
        if _address(hop) is None:
            # Whatever stands left of an unreadable hop cannot be told apart from forgery.
            break
        client = hop
        if not proxies.trusts(hop):
            break
    return client


class ForwardedClientMiddleware:
    """Sets the request's client from X-Forwarded-For when its peer is a trusted proxy."""

    def __init__(self, app: ASGIApp, *, proxies: TrustedProxies) -> None:
        self.app = app
        self.proxies = proxies

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] == "http" and self.proxies:
            peer_host, peer_port = scope.get("client") or ("", 0)
            state = scope.setdefault("state", {})
            if self.proxies.trusts(peer_host):
                state["via_proxy"] = True
                values = [value.decode("latin-1") for name, value in scope["headers"] if name == b"x-forwarded-for"]
                client = client_address(peer_host, ", ".join(values) or None, self.proxies)
                scope["client"] = (client, peer_port if client == peer_host else 0)
        await self.app(scope, receive, send)
