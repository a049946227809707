from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.domain_view import DomainView
from ...models.error_body import ErrorBody
from ...models.register_domain import RegisterDomain
from typing import cast



def _get_kwargs(
    *,
    body: RegisterDomain,

) -> dict[str, Any]:
    headers: dict[str, Any] = {}


    

    

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/v1/domains",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> DomainView | ErrorBody | None:
    if response.status_code == 201:
        response_201 = DomainView.from_dict(response.json())



        return response_201

    if response.status_code == 409:
        response_409 = ErrorBody.from_dict(response.json())



        return response_409

    if response.status_code == 422:
        response_422 = ErrorBody.from_dict(response.json())



        return response_422

    if response.status_code == 429:
        response_429 = ErrorBody.from_dict(response.json())



        return response_429

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[DomainView | ErrorBody]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: RegisterDomain,

) -> Response[DomainView | ErrorBody]:
    """ Register a domain of your own: `domain.toml`, `api.rs` and optionally `oracle.rs`, as the
    built-in domains have them. Both sources are untrusted code: they are validated and compiled
    like any model program before the domain is kept. Visible to you only.

    Args:
        body (RegisterDomain): `POST /v1/domains`: a domain of the caller's own, in the built-in
            domains' folder layout.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[DomainView | ErrorBody]
     """


    kwargs = _get_kwargs(
        body=body,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    *,
    client: AuthenticatedClient | Client,
    body: RegisterDomain,

) -> DomainView | ErrorBody | None:
    """ Register a domain of your own: `domain.toml`, `api.rs` and optionally `oracle.rs`, as the
    built-in domains have them. Both sources are untrusted code: they are validated and compiled
    like any model program before the domain is kept. Visible to you only.

    Args:
        body (RegisterDomain): `POST /v1/domains`: a domain of the caller's own, in the built-in
            domains' folder layout.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        DomainView | ErrorBody
     """


    return sync_detailed(
        client=client,
body=body,

    ).parsed

async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: RegisterDomain,

) -> Response[DomainView | ErrorBody]:
    """ Register a domain of your own: `domain.toml`, `api.rs` and optionally `oracle.rs`, as the
    built-in domains have them. Both sources are untrusted code: they are validated and compiled
    like any model program before the domain is kept. Visible to you only.

    Args:
        body (RegisterDomain): `POST /v1/domains`: a domain of the caller's own, in the built-in
            domains' folder layout.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[DomainView | ErrorBody]
     """


    kwargs = _get_kwargs(
        body=body,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    body: RegisterDomain,

) -> DomainView | ErrorBody | None:
    """ Register a domain of your own: `domain.toml`, `api.rs` and optionally `oracle.rs`, as the
    built-in domains have them. Both sources are untrusted code: they are validated and compiled
    like any model program before the domain is kept. Visible to you only.

    Args:
        body (RegisterDomain): `POST /v1/domains`: a domain of the caller's own, in the built-in
            domains' folder layout.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        DomainView | ErrorBody
     """


    return (await asyncio_detailed(
        client=client,
body=body,

    )).parsed
