from http import HTTPStatus
from typing import Any, cast
from urllib.parse import quote

import httpx

from ...client import AuthenticatedClient, Client
from ...types import Response, UNSET
from ... import errors

from ...models.deleted import Deleted
from ...models.error_body import ErrorBody
from ...types import UNSET, Unset
from typing import cast



def _get_kwargs(
    name: str,
    *,
    cascade: bool | Unset = UNSET,

) -> dict[str, Any]:
    

    

    params: dict[str, Any] = {}

    params["cascade"] = cascade


    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}


    _kwargs: dict[str, Any] = {
        "method": "delete",
        "url": "/v1/domains/{name}".format(name=quote(str(name), safe=""),),
        "params": params,
    }


    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Deleted | ErrorBody | None:
    if response.status_code == 200:
        response_200 = Deleted.from_dict(response.json())



        return response_200

    if response.status_code == 403:
        response_403 = ErrorBody.from_dict(response.json())



        return response_403

    if response.status_code == 404:
        response_404 = ErrorBody.from_dict(response.json())



        return response_404

    if response.status_code == 409:
        response_409 = ErrorBody.from_dict(response.json())



        return response_409

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Response[Deleted | ErrorBody]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    name: str,
    *,
    client: AuthenticatedClient | Client,
    cascade: bool | Unset = UNSET,

) -> Response[Deleted | ErrorBody]:
    """ Delete a domain of your own: refused (409 `referenced`, naming them) while datasets,
    learning runs, model sets, programs, sessions or experiments of it are stored, unless
    `?cascade=true`, which deletes exactly those too; refused (409 `in_use`) while any of it is
    live (an open session, a queued or running job). Built-in domains cannot be deleted (403).

    Args:
        name (str):
        cascade (bool | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Deleted | ErrorBody]
     """


    kwargs = _get_kwargs(
        name=name,
cascade=cascade,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    name: str,
    *,
    client: AuthenticatedClient | Client,
    cascade: bool | Unset = UNSET,

) -> Deleted | ErrorBody | None:
    """ Delete a domain of your own: refused (409 `referenced`, naming them) while datasets,
    learning runs, model sets, programs, sessions or experiments of it are stored, unless
    `?cascade=true`, which deletes exactly those too; refused (409 `in_use`) while any of it is
    live (an open session, a queued or running job). Built-in domains cannot be deleted (403).

    Args:
        name (str):
        cascade (bool | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Deleted | ErrorBody
     """


    return sync_detailed(
        name=name,
client=client,
cascade=cascade,

    ).parsed

async def asyncio_detailed(
    name: str,
    *,
    client: AuthenticatedClient | Client,
    cascade: bool | Unset = UNSET,

) -> Response[Deleted | ErrorBody]:
    """ Delete a domain of your own: refused (409 `referenced`, naming them) while datasets,
    learning runs, model sets, programs, sessions or experiments of it are stored, unless
    `?cascade=true`, which deletes exactly those too; refused (409 `in_use`) while any of it is
    live (an open session, a queued or running job). Built-in domains cannot be deleted (403).

    Args:
        name (str):
        cascade (bool | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Deleted | ErrorBody]
     """


    kwargs = _get_kwargs(
        name=name,
cascade=cascade,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    name: str,
    *,
    client: AuthenticatedClient | Client,
    cascade: bool | Unset = UNSET,

) -> Deleted | ErrorBody | None:
    """ Delete a domain of your own: refused (409 `referenced`, naming them) while datasets,
    learning runs, model sets, programs, sessions or experiments of it are stored, unless
    `?cascade=true`, which deletes exactly those too; refused (409 `in_use`) while any of it is
    live (an open session, a queued or running job). Built-in domains cannot be deleted (403).

    Args:
        name (str):
        cascade (bool | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Deleted | ErrorBody
     """


    return (await asyncio_detailed(
        name=name,
client=client,
cascade=cascade,

    )).parsed
