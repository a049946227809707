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
    id: str,
    *,
    cascade: bool | Unset = UNSET,

) -> dict[str, Any]:
    

    

    params: dict[str, Any] = {}

    params["cascade"] = cascade


    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}


    _kwargs: dict[str, Any] = {
        "method": "delete",
        "url": "/v1/learning-runs/{id}".format(id=quote(str(id), safe=""),),
        "params": params,
    }


    return _kwargs



def _parse_response(*, client: AuthenticatedClient | Client, response: httpx.Response) -> Deleted | ErrorBody | None:
    if response.status_code == 200:
        response_200 = Deleted.from_dict(response.json())



        return response_200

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
    id: str,
    *,
    client: AuthenticatedClient | Client,
    cascade: bool | Unset = UNSET,

) -> Response[Deleted | ErrorBody]:
    """ Delete a learning run (its tree and every LLM exchange with it): refused (409 `referenced`, naming
    them) while its model set, the experiments that made it or runs that continue or replay it refer to
    it,
    unless `?cascade=true`, which deletes exactly those too (and what refers to them); refused
    (409 `in_use`) while any of it is live.

    Args:
        id (str):
        cascade (bool | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Deleted | ErrorBody]
     """


    kwargs = _get_kwargs(
        id=id,
cascade=cascade,

    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)

def sync(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    cascade: bool | Unset = UNSET,

) -> Deleted | ErrorBody | None:
    """ Delete a learning run (its tree and every LLM exchange with it): refused (409 `referenced`, naming
    them) while its model set, the experiments that made it or runs that continue or replay it refer to
    it,
    unless `?cascade=true`, which deletes exactly those too (and what refers to them); refused
    (409 `in_use`) while any of it is live.

    Args:
        id (str):
        cascade (bool | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Deleted | ErrorBody
     """


    return sync_detailed(
        id=id,
client=client,
cascade=cascade,

    ).parsed

async def asyncio_detailed(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    cascade: bool | Unset = UNSET,

) -> Response[Deleted | ErrorBody]:
    """ Delete a learning run (its tree and every LLM exchange with it): refused (409 `referenced`, naming
    them) while its model set, the experiments that made it or runs that continue or replay it refer to
    it,
    unless `?cascade=true`, which deletes exactly those too (and what refers to them); refused
    (409 `in_use`) while any of it is live.

    Args:
        id (str):
        cascade (bool | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[Deleted | ErrorBody]
     """


    kwargs = _get_kwargs(
        id=id,
cascade=cascade,

    )

    response = await client.get_async_httpx_client().request(
        **kwargs
    )

    return _build_response(client=client, response=response)

async def asyncio(
    id: str,
    *,
    client: AuthenticatedClient | Client,
    cascade: bool | Unset = UNSET,

) -> Deleted | ErrorBody | None:
    """ Delete a learning run (its tree and every LLM exchange with it): refused (409 `referenced`, naming
    them) while its model set, the experiments that made it or runs that continue or replay it refer to
    it,
    unless `?cascade=true`, which deletes exactly those too (and what refers to them); refused
    (409 `in_use`) while any of it is live.

    Args:
        id (str):
        cascade (bool | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Deleted | ErrorBody
     """


    return (await asyncio_detailed(
        id=id,
client=client,
cascade=cascade,

    )).parsed
